using System.Globalization;
using System.Text;
using System.Text.Json;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// The result of <see cref="Evaluator.Evaluate(MarkerRepair.Core.Takes.Take, Func{MarkerRepair.Core.Takes.Take, MarkerRepair.Core.Takes.Take}, EvaluationOptions?, IProgress{double}?)"/>:
/// one row per scenario, gap length and method, the count of clean samples the repairs changed, the
/// segments used and notes (trials that could not be placed). Errors in millimetres. Immutable.
/// </summary>
public sealed class EvaluationReport
{
    /// <summary>Version of the JSON layout written by <see cref="ToJson"/>.</summary>
    public const int JsonVersion = 1;

    internal EvaluationReport(
        double frameRateHz,
        int frameCount,
        IReadOnlyList<string> markerNames,
        EvaluationOptions options,
        IReadOnlyList<string> methods,
        IReadOnlyList<EvaluationRow> rows,
        long cleanSamplesChecked,
        int repairCalls,
        IReadOnlyList<MarkerGroup>? segments,
        IReadOnlyList<string> notes,
        IReadOnlyDictionary<string, long>? changedAlsoInCleanTake = null,
        IReadOnlyDictionary<string, long>? changedSourceFilled = null)
    {
        _changedAlsoInCleanTake = changedAlsoInCleanTake ?? new Dictionary<string, long>();
        _changedSourceFilled = changedSourceFilled ?? new Dictionary<string, long>();
        FrameRateHz = frameRateHz;
        FrameCount = frameCount;
        MarkerNames = markerNames;
        Seed = options.Seed;
        UntouchedSeconds = options.UntouchedSeconds;
        ChangedThresholdMm = options.ChangedThresholdMm;
        Methods = methods;
        Rows = rows;
        CleanSamplesChecked = cleanSamplesChecked;
        RepairCalls = repairCalls;
        Segments = segments;
        Notes = notes;
        long changed = 0;
        foreach (var row in rows)
        {
            changed += row.ChangedClean ?? 0;
        }
        ChangedCleanSamples = changed;
    }

    /// <summary>Frame rate of the evaluated take, Hz.</summary>
    public double FrameRateHz { get; }

    /// <summary>Frames of the evaluated take.</summary>
    public int FrameCount { get; }

    /// <summary>Marker labels of the evaluated take.</summary>
    public IReadOnlyList<string> MarkerNames { get; }

    /// <summary>Seed of the trial placement.</summary>
    public int Seed { get; }

    /// <summary>Seconds at the start left untouched.</summary>
    public double UntouchedSeconds { get; }

    /// <summary>Threshold for a changed clean sample, millimetres.</summary>
    public double ChangedThresholdMm { get; }

    /// <summary>The repairs evaluated (their names), in order.</summary>
    public IReadOnlyList<string> Methods { get; }

    /// <summary>All rows: by scenario, gap length, then the repairs followed by the references.</summary>
    public IReadOnlyList<EvaluationRow> Rows { get; }

    /// <summary>Clean samples (with truth, not corrupted) the repairs changed by more than
    /// <see cref="ChangedThresholdMm"/> or left missing, summed over every repair and corrupted take.
    /// A repair that passes measurements through has 0.</summary>
    public long ChangedCleanSamples { get; }

    /// <summary>Clean samples checked for each repair, summed over the corrupted takes.</summary>
    public long CleanSamplesChecked { get; }

    /// <summary>Calls made to each repair (one per corrupted take).</summary>
    public int RepairCalls { get; }

    /// <summary>The marker groups of the segment scenario, or null when it was not run.</summary>
    public IReadOnlyList<MarkerGroup>? Segments { get; }

    /// <summary>Notes: gap lengths that did not fit, trials that could not be placed.</summary>
    public IReadOnlyList<string> Notes { get; }

    /// <summary>The row of a scenario, gap length (0 for spike and swap) and method, or null.</summary>
    public EvaluationRow? Find(Scenario scenario, int gapFrames, string method)
    {
        foreach (var row in Rows)
        {
            if (row.Scenario == scenario && row.GapFrames == gapFrames && row.Method == method)
            {
                return row;
            }
        }
        return null;
    }

    private readonly IReadOnlyDictionary<string, long> _changedAlsoInCleanTake;

    /// <summary>Of <see cref="ChangedCleanFor"/>, the samples the repair changes in the uncorrupted take as well: the
    /// take's own glitches (spikes, swaps) that it rejects whatever was hidden. The rest were changed because of the
    /// corruption.</summary>
    public long ChangedCleanAlsoInCleanTakeFor(string method) => _changedAlsoInCleanTake.TryGetValue(method, out var n) ? n : 0;

    private readonly IReadOnlyDictionary<string, long> _changedSourceFilled;

    /// <summary>Of <see cref="ChangedCleanFor"/>, and not among <see cref="ChangedCleanAlsoInCleanTakeFor"/>, the samples
    /// the take's source had gap-filled by linear interpolation (a moving marker exactly on the straight line between its
    /// neighbours, see <see cref="SourceFilledSamples"/>): not measurements, though the uncorrupted take's repair let them be.</summary>
    public long ChangedCleanSourceFilledFor(string method) => _changedSourceFilled.TryGetValue(method, out var n) ? n : 0;

    /// <summary>Of <see cref="ChangedCleanFor"/>, the measurements the corruption made the repair change: neither the
    /// take's own glitches nor its source's fills. The floor is none.</summary>
    public long ChangedCleanMeasurementsFor(string method) =>
        ChangedCleanFor(method) - ChangedCleanAlsoInCleanTakeFor(method) - ChangedCleanSourceFilledFor(method);

    /// <summary>Changed clean samples of one repair, summed over its rows.</summary>
    public long ChangedCleanFor(string method)
    {
        long changed = 0;
        foreach (var row in Rows)
        {
            if (row.Method == method)
            {
                changed += row.ChangedClean ?? 0;
            }
        }
        return changed;
    }

    /// <summary>
    /// The report as JSON (UTF-8 text) with stable camelCase property names: version, frameRateHz,
    /// frames, markers, seed, untouchedSeconds, changedThresholdMm, methods, repairCalls,
    /// changedCleanSamples, changedCleanAlsoInCleanTake {method: count}, changedCleanSourceFilled {method: count},
    /// changedCleanMeasurements {method: count}, cleanSamplesChecked, segments [{name, markers [labels]}], notes, and rows
    /// [{scenario, gapFrames, gapSeconds, method, rmseMm, meanMm, p95Mm, samples, unfilledFraction, trials,
    /// changedClean}]. Non-finite numbers (no samples) are written as null.
    /// </summary>
    public string ToJson(bool indented = true)
    {
        using var stream = new MemoryStream();
        using (var w = new Utf8JsonWriter(stream, new JsonWriterOptions { Indented = indented }))
        {
            w.WriteStartObject();
            w.WriteNumber("version", JsonVersion);
            w.WriteNumber("frameRateHz", FrameRateHz);
            w.WriteNumber("frames", FrameCount);
            w.WriteNumber("markers", MarkerNames.Count);
            w.WriteNumber("seed", Seed);
            w.WriteNumber("untouchedSeconds", UntouchedSeconds);
            w.WriteNumber("changedThresholdMm", ChangedThresholdMm);
            w.WriteStartArray("methods");
            foreach (var m in Methods)
            {
                w.WriteStringValue(m);
            }
            w.WriteEndArray();
            w.WriteNumber("repairCalls", RepairCalls);
            w.WriteNumber("changedCleanSamples", ChangedCleanSamples);
            w.WriteStartObject("changedCleanAlsoInCleanTake");
            foreach (var m in Methods)
            {
                w.WriteNumber(m, ChangedCleanAlsoInCleanTakeFor(m));
            }
            w.WriteEndObject();
            w.WriteStartObject("changedCleanSourceFilled");
            foreach (var m in Methods)
            {
                w.WriteNumber(m, ChangedCleanSourceFilledFor(m));
            }
            w.WriteEndObject();
            w.WriteStartObject("changedCleanMeasurements");
            foreach (var m in Methods)
            {
                w.WriteNumber(m, ChangedCleanMeasurementsFor(m));
            }
            w.WriteEndObject();
            w.WriteNumber("cleanSamplesChecked", CleanSamplesChecked);
            if (Segments is null)
            {
                w.WriteNull("segments");
            }
            else
            {
                w.WriteStartArray("segments");
                foreach (var g in Segments)
                {
                    w.WriteStartObject();
                    w.WriteString("name", g.Name);
                    w.WriteStartArray("markers");
                    foreach (var m in g.Markers)
                    {
                        w.WriteStringValue(MarkerNames[m]);
                    }
                    w.WriteEndArray();
                    w.WriteEndObject();
                }
                w.WriteEndArray();
            }
            w.WriteStartArray("notes");
            foreach (var n in Notes)
            {
                w.WriteStringValue(n);
            }
            w.WriteEndArray();
            w.WriteStartArray("rows");
            foreach (var r in Rows)
            {
                w.WriteStartObject();
                w.WriteString("scenario", r.ScenarioName);
                w.WriteNumber("gapFrames", r.GapFrames);
                Number(w, "gapSeconds", r.GapSeconds);
                w.WriteString("method", r.Method);
                Number(w, "rmseMm", r.RmseMm);
                Number(w, "meanMm", r.MeanMm);
                Number(w, "p95Mm", r.P95Mm);
                w.WriteNumber("samples", r.Samples);
                Number(w, "unfilledFraction", r.UnfilledFraction);
                w.WriteNumber("trials", r.Trials);
                if (r.ChangedClean is { } c)
                {
                    w.WriteNumber("changedClean", c);
                }
                else
                {
                    w.WriteNull("changedClean");
                }
                w.WriteEndObject();
            }
            w.WriteEndArray();
            w.WriteEndObject();
        }
        return Encoding.UTF8.GetString(stream.ToArray());
    }

    /// <summary>The rows as a plain-text table with aligned columns, then the changed-clean counts and notes.</summary>
    public string ToTable()
    {
        string[] header = ["scenario", "gap fr", "gap s", "method", "RMSE mm", "mean mm", "p95 mm", "samples", "unfilled", "trials", "changed"];
        bool[] right = [false, true, true, false, true, true, true, true, true, true, true];
        var cells = new List<string[]>(Rows.Count + 1) { header };
        foreach (var r in Rows)
        {
            var gap = ScenarioNames.IsGap(r.Scenario);
            cells.Add(
            [
                r.ScenarioName,
                gap ? r.GapFrames.ToString(CultureInfo.InvariantCulture) : "-",
                gap ? r.GapSeconds.ToString("0.000", CultureInfo.InvariantCulture) : "-",
                r.Method,
                Format(r.RmseMm, "0.00"),
                Format(r.MeanMm, "0.00"),
                Format(r.P95Mm, "0.00"),
                r.Samples.ToString(CultureInfo.InvariantCulture),
                double.IsFinite(r.UnfilledFraction) ? (100 * r.UnfilledFraction).ToString("0.0", CultureInfo.InvariantCulture) + "%" : "-",
                r.Trials.ToString(CultureInfo.InvariantCulture),
                r.ChangedClean?.ToString(CultureInfo.InvariantCulture) ?? "-",
            ]);
        }
        var widths = new int[header.Length];
        foreach (var row in cells)
        {
            for (var c = 0; c < row.Length; c++)
            {
                widths[c] = Math.Max(widths[c], row[c].Length);
            }
        }
        var sb = new StringBuilder();
        for (var i = 0; i < cells.Count; i++)
        {
            var row = cells[i];
            for (var c = 0; c < row.Length; c++)
            {
                if (c > 0)
                {
                    sb.Append("  ");
                }
                sb.Append(right[c] ? row[c].PadLeft(widths[c]) : row[c].PadRight(widths[c]));
            }
            TrimEnd(sb);
            sb.Append('\n');
            if (i == 0)
            {
                var total = 0;
                foreach (var wdt in widths)
                {
                    total += wdt;
                }
                sb.Append('-', total + 2 * (widths.Length - 1)).Append('\n');
            }
        }
        sb.Append('\n');
        foreach (var m in Methods)
        {
            sb.Append(CultureInfo.InvariantCulture, $"clean samples changed by more than {ChangedThresholdMm:0.###} mm by {m}: {ChangedCleanFor(m)} of {CleanSamplesChecked}\n");
            sb.Append(CultureInfo.InvariantCulture, $"  of which {ChangedCleanAlsoInCleanTakeFor(m)} are changed when the uncorrupted take is repaired too (the take's own glitches)\n");
            sb.Append(CultureInfo.InvariantCulture, $"  and {ChangedCleanSourceFilledFor(m)} more are samples the take's source had gap-filled (a moving marker exactly on the straight line between its neighbours: not measurements)\n");
            sb.Append(CultureInfo.InvariantCulture, $"  leaving {ChangedCleanMeasurementsFor(m)} measurements changed because of the corruption\n");
        }
        foreach (var n in Notes)
        {
            sb.Append("note: ").Append(n).Append('\n');
        }
        return sb.ToString();
    }

    private static void Number(Utf8JsonWriter w, string name, double value)
    {
        if (double.IsFinite(value))
        {
            w.WriteNumber(name, value);
        }
        else
        {
            w.WriteNull(name);
        }
    }

    private static string Format(double value, string format) =>
        double.IsFinite(value) ? value.ToString(format, CultureInfo.InvariantCulture) : "-";

    private static void TrimEnd(StringBuilder sb)
    {
        while (sb.Length > 0 && sb[^1] == ' ')
        {
            sb.Length--;
        }
    }
}
