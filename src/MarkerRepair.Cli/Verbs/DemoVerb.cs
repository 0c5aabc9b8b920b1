using System.CommandLine;
using System.Diagnostics;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Live;
using MarkerRepair.Cli.Plots;
using MarkerRepair.Cli.Repair;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary>
/// <c>demo [--out DIR]</c>: the README's main job. Repairs the shipped synthetic take end to end (output take,
/// report, plots), prints its error against the shipped truth, then runs the same take through the live
/// NatNet loop on loopback (serve, live, client) and compares what arrived with the truth.
/// </summary>
internal static class DemoVerb
{
    public const string SampleTake = "samples/takes/walk-120hz.c3d";

    public static Command Create(CliConsole console)
    {
        var outDir = new Option<string>("--out") { Description = "Folder for the repaired take, the report and the plots.", DefaultValueFactory = _ => "demo-output" };
        var input = new Option<string?>("--input") { Description = "Another corrupted take to use (its truth must be beside it as NAME.truth.EXT)." };
        var noNetwork = new Option<bool>("--no-network") { Description = "Skip the live NatNet part." };
        var seconds = new Option<double>("--network-seconds") { Description = "How much of the take to stream through the live loop (s).", DefaultValueFactory = _ => 10 };
        var command = new Command("demo", "Repair the shipped synthetic take end to end with a report and plots, compare with its truth, then run it through the live NatNet loop on loopback.")
        {
            outDir, input, noNetwork, seconds,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var takePath = parse.GetValue(input) ?? FindSample(SampleTake);
            var truthPath = SynthVerb.TruthPathFor(takePath);
            if (!File.Exists(truthPath))
            {
                throw new UsageException($"{truthPath}: the truth of {takePath} is missing");
            }
            var dir = parse.GetValue(outDir)!;
            Directory.CreateDirectory(dir);
            var ic = CultureInfo.InvariantCulture;
            var take = TakeFiles.Read(takePath);
            var truth = TakeFiles.Read(truthPath);
            console.Out.WriteLine(string.Create(ic, $"take:   {takePath}: {take.FrameCount} frames at {take.FrameRateHz:0.###} Hz, {take.MarkerCount} markers, {100.0 * take.Positions.Count(p => !p.IsValid) / take.Positions.Length:0.00}% missing"));

            var options = RepairOptions.Default;
            var watch = Stopwatch.StartNew();
            var result = Busy.RunWithProgress(console, "Repairing", p => TakeRepairer.Repair(take, options, p, RepairStageFactory.For(RepairMode.Realtime, null)));
            watch.Stop();
            var outTake = Path.Combine(dir, "repaired.c3d");
            TakeFiles.Write(result.Output, outTake, null, takePath);
            var reportPath = Path.Combine(dir, "report.json");
            RepairReportWriter.Write(reportPath, RepairReportWriter.Build(takePath, outTake, result, watch.Elapsed.TotalSeconds), takePath);
            var plots = MotionCurvePlots.Write(take, result.Output, Path.Combine(dir, "plots"));
            var t = result.Totals;
            console.Out.WriteLine(string.Create(ic,
                $"repair: realtime, {watch.Elapsed.TotalMilliseconds:0} ms; measured {t.Measured}, filled {t.Filled}, corrected {t.Corrected}, unavailable {t.Unavailable}; {result.Events.Count} events"));
            console.Out.WriteLine($"wrote:  {outTake}, {reportPath}, {plots.Count} plots in {Path.Combine(dir, "plots")}");
            var score = TruthComparison.Compare(take, result.Output, truth);
            console.Out.WriteLine(score.Describe("against the truth"));

            if (!parse.GetValue(noNetwork))
            {
                var net = LiveLoopDemo.Run(console, take, truth, parse.GetValue(seconds));
                console.Out.WriteLine(net);
            }
            return ExitCodes.Ok;
        }));
        return command;
    }

    /// <summary>Finds a file of the repository's samples from the working folder or the executable's folder upwards.</summary>
    public static string FindSample(string relative)
    {
        foreach (var start in new[] { Environment.CurrentDirectory, AppContext.BaseDirectory })
        {
            for (var dir = new DirectoryInfo(start); dir is not null; dir = dir.Parent)
            {
                var candidate = Path.Combine(dir.FullName, relative);
                if (File.Exists(candidate))
                {
                    return candidate;
                }
            }
        }
        throw new UsageException($"{relative} not found above {Environment.CurrentDirectory}: run from the repository, or give --input");
    }
}
