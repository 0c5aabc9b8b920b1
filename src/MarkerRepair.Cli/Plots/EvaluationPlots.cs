using MarkerRepair.Core.Evaluation;
using ScottPlot;

namespace MarkerRepair.Cli.Plots;

/// <summary>Error (RMSE, mm) against gap length (s) per method, one PNG per gap scenario, and one bar chart for spike/swap.</summary>
internal static class EvaluationPlots
{
    public static IReadOnlyList<string> Write(EvaluationReport report, string directory)
    {
        Directory.CreateDirectory(directory);
        var written = new List<string>();
        var palette = new ScottPlot.Palettes.Category10();
        foreach (var scenario in report.Rows.Select(r => r.Scenario).Distinct())
        {
            var rows = report.Rows.Where(r => r.Scenario == scenario).ToList();
            var plot = new Plot();
            var methods = rows.Select(r => r.Method).Distinct().ToList();
            var path = Path.Combine(directory, $"evaluate-{ScenarioNames.Name(scenario)}.png");
            if (ScenarioNames.IsGap(scenario))
            {
                for (var i = 0; i < methods.Count; i++)
                {
                    var mr = rows.Where(r => r.Method == methods[i] && double.IsFinite(r.RmseMm)).OrderBy(r => r.GapSeconds).ToList();
                    if (mr.Count == 0)
                    {
                        continue;
                    }
                    var line = plot.Add.Scatter(mr.Select(r => r.GapSeconds).ToArray(), mr.Select(r => r.RmseMm).ToArray(), palette.GetColor(i));
                    line.LegendText = methods[i];
                    line.LineWidth = ReferenceNames.IsReference(methods[i]) ? 1.5f : 3f;
                    line.MarkerSize = 6;
                }
                plot.XLabel("gap length (s)");
                plot.YLabel("RMSE over hidden samples (mm)");
                plot.Axes.SetLimitsY(0, double.NaN);
            }
            else
            {
                for (var i = 0; i < methods.Count; i++)
                {
                    var mr = rows.Where(r => r.Method == methods[i] && double.IsFinite(r.RmseMm)).ToList();
                    if (mr.Count == 0)
                    {
                        continue;
                    }
                    var bar = plot.Add.Bar(i, mr.Average(r => r.RmseMm));
                    bar.Color = palette.GetColor(i);
                }
                plot.Axes.Bottom.SetTicks(Enumerable.Range(0, methods.Count).Select(i => (double)i).ToArray(), methods.ToArray());
                plot.YLabel("RMSE over corrupted samples (mm)");
            }
            plot.Title($"evaluate: {ScenarioNames.Name(scenario)} ({report.FrameRateHz:0.###} Hz, seed {report.Seed})");
            // Errors grow with the gap length: the upper left corner is where the lines are not.
            plot.ShowLegend(Alignment.UpperLeft);
            plot.SavePng(path, 1000, 650);
            written.Add(path);
        }
        return written;
    }
}
