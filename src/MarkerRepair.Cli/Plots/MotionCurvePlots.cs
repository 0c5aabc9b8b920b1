using MarkerRepair.Core.Takes;
using ScottPlot;

namespace MarkerRepair.Cli.Plots;

/// <summary>
/// The paper's Figure 5 for any take: x, y and z (mm) against time (s) of the most-repaired markers,
/// the input in grey, the repaired output in colour, repaired spans shaded. One PNG per marker.
/// </summary>
internal static class MotionCurvePlots
{
    /// <summary>Writes up to <paramref name="count"/> PNGs into <paramref name="directory"/>; returns their paths.</summary>
    public static IReadOnlyList<string> Write(Take before, Take after, string directory, int count = 6)
    {
        Directory.CreateDirectory(directory);
        var provenance = after.Provenance ?? after.EnsureProvenance();
        var n = after.MarkerCount;
        var repaired = new int[n];
        for (var f = 0; f < after.FrameCount; f++)
        {
            for (var m = 0; m < n; m++)
            {
                if (IsRepaired(provenance[f * n + m]))
                {
                    repaired[m]++;
                }
            }
        }
        var order = Enumerable.Range(0, n).Where(m => repaired[m] > 0).OrderByDescending(m => repaired[m]).ThenBy(m => m).Take(count).ToArray();
        var written = new List<string>();
        foreach (var m in order)
        {
            var path = Path.Combine(directory, $"curve-{written.Count + 1:00}-{Sanitize(after.MarkerNames[m])}.png");
            WriteMarker(before, after, m, path);
            written.Add(path);
        }
        return written;
    }

    private static bool IsRepaired(SampleProvenance p) =>
        p is SampleProvenance.Predicted or SampleProvenance.Corrected or SampleProvenance.RigidBody or SampleProvenance.Skeleton or SampleProvenance.Relabelled;

    private static void WriteMarker(Take before, Take after, int marker, string path)
    {
        var frames = after.FrameCount;
        var n = after.MarkerCount;
        var time = new double[frames];
        for (var f = 0; f < frames; f++)
        {
            time[f] = f / after.FrameRateHz;
        }
        var provenance = after.Provenance!;
        var multiplot = new Multiplot();
        multiplot.AddPlots(3);
        string[] axes = ["X", "Y", "Z"];
        for (var axis = 0; axis < 3; axis++)
        {
            var plot = multiplot.Subplots.GetPlot(axis);
            // Shade the repaired spans first so the curves are drawn over them.
            var start = -1;
            for (var f = 0; f <= frames; f++)
            {
                var rep = f < frames && IsRepaired(provenance[f * n + marker]);
                if (rep && start < 0)
                {
                    start = f;
                }
                else if (!rep && start >= 0)
                {
                    var span = plot.Add.HorizontalSpan(time[start] - 0.5 / after.FrameRateHz, time[f - 1] + 0.5 / after.FrameRateHz, Colors.Orange.WithAlpha(0.18));
                    span.LineWidth = 0;
                    start = -1;
                }
            }
            AddSegments(plot, time, before, marker, axis, Colors.Gray.WithAlpha(0.7), 5, axis == 0 ? "input" : null);
            AddSegments(plot, time, after, marker, axis, Colors.Blue, 1, axis == 0 ? "repaired" : null);
            plot.YLabel(axes[axis] + " (mm)");
            if (axis == 0)
            {
                plot.Title(after.MarkerNames[marker] + ": input (grey), repaired (blue), repaired spans shaded");
                plot.ShowLegend();
            }
            if (axis == 2)
            {
                plot.XLabel("time (s)");
            }
        }
        multiplot.SavePng(path, 1400, 900);
    }

    /// <summary>Adds one line per run of valid samples (gaps stay gaps).</summary>
    private static void AddSegments(Plot plot, double[] time, Take take, int marker, int axis, Color color, float width, string? legend)
    {
        var xs = new List<double>();
        var ys = new List<double>();
        var labelled = false;
        for (var f = 0; f <= take.FrameCount; f++)
        {
            var valid = f < take.FrameCount && take.IsPresent(f, marker);
            if (valid)
            {
                xs.Add(time[f]);
                ys.Add(take.Get(f, marker)[axis] * 1000.0);
            }
            else if (xs.Count > 0)
            {
                var line = plot.Add.ScatterLine(xs.ToArray(), ys.ToArray(), color);
                line.LineWidth = width;
                if (legend is not null && !labelled)
                {
                    line.LegendText = legend;
                    labelled = true;
                }
                xs.Clear();
                ys.Clear();
            }
        }
    }

    private static string Sanitize(string name)
    {
        var chars = name.ToCharArray();
        for (var i = 0; i < chars.Length; i++)
        {
            if (!char.IsLetterOrDigit(chars[i]) && chars[i] != '-' && chars[i] != '_')
            {
                chars[i] = '_';
            }
        }
        return new string(chars);
    }
}
