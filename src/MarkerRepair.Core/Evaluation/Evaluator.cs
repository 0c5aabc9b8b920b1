using System.Globalization;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// Measures a repair against ground truth: hides, displaces or swaps samples of a clean take in the
/// scenarios of <see cref="EvaluationOptions"/> (seeded, reproducible), hands each corrupted copy to the
/// repair and reports RMSE, mean and 95th percentile of the 3-D error in millimetres over the corrupted
/// samples, beside references computed on the same corrupted copies: hold-last and constant-velocity
/// extrapolation (causal), linear and PCHIP interpolation (offline) for gaps; the corrupted values and
/// hold-last for spikes and swaps. Samples a method leaves missing are not part of its errors: they are
/// reported as its unfilled fraction, so read the two together. It also counts the clean samples a
/// repair changed by more than <see cref="EvaluationOptions.ChangedThresholdMm"/>.
/// <para>The corrupted copies carry the truth's markers, frames, units, axes, metadata and residuals
/// (NaN where hidden), but not its rigid bodies or source document, which would leak the truth.
/// Trials within a copy never overlap in time and are separated by <see cref="EvaluationOptions.TrialSpacingSeconds"/>.
/// Runs on the calling thread; thread-safe when the repair is.</para>
/// </summary>
public static class Evaluator
{
    /// <summary>Evaluates one repair, reported under the method name <c>repair</c>.</summary>
    /// <param name="truth">The clean take (metres). Missing samples in it are never scored.</param>
    /// <param name="repair">The repair: gets a corrupted take (which it may modify and return) and returns a
    /// take with the same markers and frames.</param>
    /// <param name="options">Scenarios, gap lengths, seed...; null for the defaults.</param>
    /// <param name="progress">Receives the fraction done (0 to 1) after each scenario and gap length.</param>
    /// <exception cref="ArgumentException">An option is invalid (the message names it).</exception>
    /// <exception cref="InvalidOperationException">The repair returned a take of another shape.</exception>
    public static EvaluationReport Evaluate(Take truth, Func<Take, Take> repair, EvaluationOptions? options = null, IProgress<double>? progress = null)
    {
        ArgumentNullException.ThrowIfNull(repair);
        return Evaluate(truth, [new NamedRepair("repair", repair)], options, progress);
    }

    /// <summary>Evaluates several repairs on the very same corrupted takes (for example realtime and
    /// offline, or two settings of one parameter); rows per repair, in the order given.</summary>
    /// <inheritdoc cref="Evaluate(Take, Func{Take, Take}, EvaluationOptions?, IProgress{double}?)"/>
    public static EvaluationReport Evaluate(Take truth, IReadOnlyList<NamedRepair> repairs, EvaluationOptions? options = null, IProgress<double>? progress = null)
    {
        ArgumentNullException.ThrowIfNull(truth);
        ArgumentNullException.ThrowIfNull(repairs);
        options ??= new EvaluationOptions();
        Validate(truth, repairs, options);
        return new EvaluationRun(truth, repairs, options, progress).Run();
    }

    private static void Validate(Take truth, IReadOnlyList<NamedRepair> repairs, EvaluationOptions options)
    {
        var o = options;
        if (repairs.Count == 0)
        {
            throw new ArgumentException("at least one repair is needed", nameof(repairs));
        }
        var names = new HashSet<string>(StringComparer.Ordinal);
        for (var i = 0; i < repairs.Count; i++)
        {
            var r = repairs[i] ?? throw new ArgumentException($"repairs[{i}] is null", nameof(repairs));
            if (string.IsNullOrWhiteSpace(r.Name) || r.Repair is null)
            {
                throw new ArgumentException($"repairs[{i}] needs a name and a function", nameof(repairs));
            }
            if (ReferenceNames.IsReference(r.Name))
            {
                throw new ArgumentException($"repairs[{i}] is named '{r.Name}', which is a reference's name", nameof(repairs));
            }
            if (!names.Add(r.Name))
            {
                throw new ArgumentException($"repairs[{i}]: the name '{r.Name}' is used twice", nameof(repairs));
            }
        }
        if (truth.MarkerCount == 0 || truth.FrameCount == 0)
        {
            throw new ArgumentException("the truth take has no markers or no frames", nameof(truth));
        }
        if (o.Scenarios is null || o.Scenarios.Count == 0)
        {
            throw new ArgumentException("EvaluationOptions.Scenarios: at least one scenario is needed", nameof(options));
        }
        foreach (var s in o.Scenarios)
        {
            if (!Enum.IsDefined(s))
            {
                throw new ArgumentException($"EvaluationOptions.Scenarios: unknown scenario {s}", nameof(options));
            }
        }
        var needsGaps = false;
        foreach (var s in o.Scenarios)
        {
            needsGaps |= ScenarioNames.IsGap(s);
        }
        if (needsGaps && (o.GapsFrames is null || o.GapsFrames.Count == 0))
        {
            throw new ArgumentException("EvaluationOptions.GapsFrames: at least one gap length is needed", nameof(options));
        }
        if (o.GapsFrames is not null)
        {
            for (var i = 0; i < o.GapsFrames.Count; i++)
            {
                if (o.GapsFrames[i] < 1)
                {
                    throw new ArgumentException(string.Create(CultureInfo.InvariantCulture, $"EvaluationOptions.GapsFrames[{i}] is {o.GapsFrames[i]}; gap lengths are at least 1 frame"), nameof(options));
                }
            }
        }
        NonNegative(o.UntouchedSeconds, "UntouchedSeconds", nameof(options));
        NonNegative(o.TrialSpacingSeconds, "TrialSpacingSeconds", nameof(options));
        NonNegative(o.ChangedThresholdMm, "ChangedThresholdMm", nameof(options));
        if (o.TrialsPerGap < 0)
        {
            throw new ArgumentException("EvaluationOptions.TrialsPerGap must be 0 (automatic) or positive", nameof(options));
        }
        if (!(o.MultiFraction > 0 && o.MultiFraction <= 1))
        {
            throw new ArgumentException("EvaluationOptions.MultiFraction must be in (0, 1]", nameof(options));
        }
        if (!(o.MinSpikeMm > 0) || !(o.MaxSpikeMm >= o.MinSpikeMm) || !double.IsFinite(o.MaxSpikeMm))
        {
            throw new ArgumentException("EvaluationOptions.MinSpikeMm/MaxSpikeMm: need 0 < min <= max", nameof(options));
        }
        if (o.MinSpikeFrames < 1 || o.MaxSpikeFrames < o.MinSpikeFrames)
        {
            throw new ArgumentException("EvaluationOptions.MinSpikeFrames/MaxSpikeFrames: need 1 <= min <= max", nameof(options));
        }
        if (o.MinSwapFrames < 1 || o.MaxSwapFrames < o.MinSwapFrames)
        {
            throw new ArgumentException("EvaluationOptions.MinSwapFrames/MaxSwapFrames: need 1 <= min <= max", nameof(options));
        }
        if (!(o.MaxSwapDistanceMetres > 0))
        {
            throw new ArgumentException("EvaluationOptions.MaxSwapDistanceMetres must be positive", nameof(options));
        }
        if (o.Segments is { } segments)
        {
            for (var g = 0; g < segments.Count; g++)
            {
                var group = segments[g] ?? throw new ArgumentException($"EvaluationOptions.Segments[{g}] is null", nameof(options));
                for (var k = 0; k < group.Count; k++)
                {
                    if ((uint)group[k] >= (uint)truth.MarkerCount)
                    {
                        throw new ArgumentException(string.Create(CultureInfo.InvariantCulture,
                            $"EvaluationOptions.Segments[{g}][{k}] is {group[k]}; marker indices are 0..{truth.MarkerCount - 1}"), nameof(options));
                    }
                }
            }
        }

        static void NonNegative(double value, string name, string parameter)
        {
            if (!(value >= 0) || !double.IsFinite(value))
            {
                throw new ArgumentException($"EvaluationOptions.{name} must be zero or positive and finite", parameter);
            }
        }
    }
}
