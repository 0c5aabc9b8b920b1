using System.CommandLine;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Plots;
using MarkerRepair.Cli.Repair;
using MarkerRepair.Core.Evaluation;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary>
/// <c>evaluate INPUT [--scenario single,segment,multi,spike,swap] [--gaps 6,12,30,60,120,240] [--seed N]
/// [--mode realtime|offline] [--json] [--plots DIR]</c>: accuracy on a clean take used as ground truth.
/// </summary>
internal static class EvaluateVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "A clean take used as ground truth (.csv, .c3d or .trc)." };
        var scenarios = new Option<string>("--scenario") { Description = "Comma-separated scenarios: single, segment, multi, spike, swap.", DefaultValueFactory = _ => "single,segment,multi,spike,swap" };
        var gaps = new Option<string>("--gaps") { Description = "Comma-separated gap lengths in frames.", DefaultValueFactory = _ => "6,12,30,60,120,240" };
        var seed = new Option<int>("--seed") { Description = "Seed of the corruption; the same seed hides the same samples.", DefaultValueFactory = _ => 1 };
        var mode = new Option<string>("--mode")
        {
            Description = "realtime (default, causal), offline, or both (the two on the same corrupted takes).",
            DefaultValueFactory = _ => "realtime",
            HelpName = "realtime|offline|both",
        };
        mode.AcceptOnlyFromAmong("realtime", "offline", "both");
        var json = new Option<bool>("--json") { Description = "Print the report as JSON." };
        var plots = new Option<string?>("--plots") { Description = "Write PNG plots of error against gap length per method into this folder." };
        var velocityFrames = new Option<string?>("--velocity-frames")
        {
            Description = "Compare piecewise-velocity sampling intervals k (frames), e.g. 1,4,8: one realtime repair per k (1 = consecutive-frame velocity).",
        };
        var model = new Option<string?>("--model") { Description = "A body model from 'calibrate' for the rigid-body and skeleton stages." };
        var filterOnly = new Option<bool>("--filter-only") { Description = "Run the Kalman filter and detection alone (no rigid-body, skeleton or relabelling stages)." };
        var command = new Command(
            "evaluate",
            "Hide and corrupt samples of a clean take with a seed (single markers, whole segments, 30% of markers, spikes, swaps), repair it, " +
            "and print RMSE, mean and p95 error in mm over the corrupted samples beside hold-last, constant-velocity, linear and PCHIP references, " +
            "and how many clean samples the repair changed by more than 1 mm.")
        {
            input, scenarios, gaps, seed, mode, json, plots, velocityFrames, model, filterOnly,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var inPath = parse.GetValue(input)!;
            var options = new EvaluationOptions
            {
                Scenarios = ParseScenarios(parse.GetValue(scenarios)!),
                GapsFrames = ParseInts(parse.GetValue(gaps)!, "--gaps"),
                Seed = parse.GetValue(seed),
            };
            var bodyModel = RepairVerb.LoadModel(parse.GetValue(model));
            var stagesOff = parse.GetValue(filterOnly);
            var take = Busy.Run(console, "Reading " + inPath, () => TakeFiles.Read(inPath));
            if (take.MarkerCount == 0 || take.FrameCount == 0)
            {
                // (A Motive export of rigid bodies only has frames but no marker columns.)
                throw new UsageException(string.Create(CultureInfo.InvariantCulture,
                    $"{inPath}: {take.MarkerCount} markers and {take.FrameCount} frames: evaluate needs a take with markers to hide and corrupt"));
            }
            var repairs = new List<NamedRepair>();
            var modeText = parse.GetValue(mode)!;
            var ks = parse.GetValue(velocityFrames) is { } kText ? ParseInts(kText, "--velocity-frames") : null;
            if (modeText is "realtime" or "both")
            {
                if (ks is null)
                {
                    repairs.Add(Named("realtime", RepairOptions.Default with { Mode = RepairMode.Realtime }, bodyModel, stagesOff));
                }
                else
                {
                    foreach (var k in ks)
                    {
                        repairs.Add(Named(string.Create(CultureInfo.InvariantCulture, $"realtime-k{k}"),
                            RepairOptions.Default with { Mode = RepairMode.Realtime, VelocitySampleFrames = k }, bodyModel, stagesOff));
                    }
                }
            }
            if (modeText is "offline" or "both")
            {
                repairs.Add(Named("offline", RepairOptions.Default with { Mode = RepairMode.Offline }, bodyModel, stagesOff));
            }
            EvaluationReport report;
            try
            {
                report = Busy.RunWithProgress(console, "Evaluating", progress => Evaluator.Evaluate(take, repairs, options, progress));
            }
            catch (ArgumentException e)
            {
                throw new UsageException(e.Message, e);
            }
            console.Out.WriteLine(parse.GetValue(json) ? report.ToJson() : report.ToTable());
            if (parse.GetValue(plots) is { } dir)
            {
                var files = EvaluationPlots.Write(report, dir);
                console.Error.WriteLine($"plots: {files.Count} PNG in {dir}");
            }
            return ExitCodes.Ok;
        }));
        return command;
    }

    private static NamedRepair Named(string name, RepairOptions options, Core.Model.BodyModel? model, bool filterOnly)
    {
        var stages = filterOnly ? null : RepairStageFactory.For(options.Mode, model);
        return new NamedRepair(name, corrupted => TakeRepairer.Repair(corrupted, options, null, stages).Output);
    }

    private static List<Scenario> ParseScenarios(string text)
    {
        var list = new List<Scenario>();
        foreach (var part in text.Split(',', StringSplitOptions.RemoveEmptyEntries | StringSplitOptions.TrimEntries))
        {
            if (!ScenarioNames.TryParse(part, out var s))
            {
                throw new UsageException($"--scenario: '{part}' is not one of single, segment, multi, spike, swap");
            }
            list.Add(s);
        }
        return list.Count > 0 ? list : throw new UsageException("--scenario: no scenario given");
    }

    private static List<int> ParseInts(string text, string option)
    {
        var list = new List<int>();
        foreach (var part in text.Split(',', StringSplitOptions.RemoveEmptyEntries | StringSplitOptions.TrimEntries))
        {
            if (!int.TryParse(part, NumberStyles.Integer, CultureInfo.InvariantCulture, out var v) || v <= 0)
            {
                throw new UsageException($"{option}: '{part}' is not a positive whole number");
            }
            list.Add(v);
        }
        return list.Count > 0 ? list : throw new UsageException($"{option}: no value given");
    }
}
