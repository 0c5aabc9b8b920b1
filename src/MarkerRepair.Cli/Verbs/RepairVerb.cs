using System.CommandLine;
using System.Diagnostics;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Plots;
using MarkerRepair.Cli.Repair;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary>
/// <c>repair INPUT -o OUTPUT [--mode realtime|offline] [--model MODEL.json] [--report REPORT.json] [--plots DIR] [--no-bodies]</c>:
/// a stable contract that outside checks rely on.
/// </summary>
internal static class RepairVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "The take to repair: .csv (Motive CSV export), .c3d or .trc." };
        var output = new Option<string>("--output", "-o") { Description = "The repaired take; its extension picks the format (may differ from the input's).", Required = true };
        var mode = ModeOption.Create();
        var model = new Option<string?>("--model") { Description = "A body model from 'calibrate' (MODEL.json). Without it the model is learned from the take (causally in realtime mode)." };
        var report = new Option<string?>("--report") { Description = "Write a JSON report: per marker, samples measured, filled, corrected and unavailable, the events (gap start/end, jump, swap) with frame numbers, and per body segment the frames tracked, placed and missing and its mean marker error." };
        var plots = new Option<string?>("--plots") { Description = "Write PNG motion curves (x, y, z against time) of the most-repaired markers, before and after, into this folder." };
        var maxGap = new Option<int?>("--max-gap") { Description = "Longest gap, in frames, that is filled; beyond it the marker is reported unavailable (default 240)." };
        var maxSd = new Option<double?>("--max-sd") { Description = "Largest estimate standard deviation, in mm, that is still reported (default 500)." };
        var velocityFrames = new Option<int?>("--velocity-frames") { Description = "k of the piecewise velocity: the velocity is sampled from positions k frames apart (default 4; 1 = consecutive frames)." };
        var filterOnly = new Option<bool>("--filter-only") { Description = "Run the Kalman filter and detection alone (no rigid-body, skeleton or relabelling stages)." };
        var smooth = new Option<bool>("--smooth") { Description = "Offline mode: also smooth measured samples (off by default: clean samples pass through unchanged)." };
        var noBodies = new Option<bool>("--no-bodies") { Description = "Do not add the solved rigid-body poses and skeleton bones to the output (by default a Motive CSV output gets, per body segment, a Rigid Body and a Bone 'MarkerRepair:SEGMENT'; C3D and TRC never hold them)." };
        var units = UnitsOption.Create();
        var command = new Command(
            "repair",
            "Repair a take: fill gaps, correct jumps and undo swaps. --mode realtime (default) is strictly causal, exactly what runs live. " +
            "--mode offline uses the whole take (a body model calibrated on all of it, forward and time-reversed passes blended, and a Rauch-Tung-Striebel smoother). " +
            "Without --model the body model is learned from the take (causally, from the frames seen so far, in realtime mode). " +
            "Every marker and frame is kept; samples that could not be estimated stay empty (CSV, TRC) or invalid (C3D residual -1).")
        {
            input, output, mode, model, report, plots, maxGap, maxSd, velocityFrames, smooth, filterOnly, noBodies, units,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var inPath = parse.GetValue(input)!;
            var outPath = parse.GetValue(output)!;
            TakeFiles.FormatOf(outPath);
            var repairMode = ModeOption.Parse(parse.GetValue(mode));
            var options = RepairOptions.Default with { Mode = repairMode, SmoothMeasured = parse.GetValue(smooth), RecordBodies = !parse.GetValue(noBodies) };
            if (parse.GetValue(maxGap) is { } g)
            {
                options = options with { MaxGapFrames = g };
            }
            if (parse.GetValue(maxSd) is { } sd)
            {
                options = options with { MaxSdMetres = sd / 1000.0 };
            }
            if (parse.GetValue(velocityFrames) is { } k)
            {
                options = options with { VelocitySampleFrames = k };
            }
            try
            {
                options.Validate();
            }
            catch (ArgumentException e)
            {
                throw new UsageException(e.Message, e);
            }
            var bodyModel = LoadModel(parse.GetValue(model));
            var take = Busy.Run(console, "Reading " + inPath, () => TakeFiles.Read(inPath));
            var watch = Stopwatch.StartNew();
            // Only the plots (before against after) need the input once it is repaired; without them it is repaired in place.
            var plotDir = parse.GetValue(plots);
            var result = Busy.RunWithProgress(console, "Repairing", progress =>
                TakeRepairer.Repair(take, options, progress, parse.GetValue(filterOnly) ? null : RepairStageFactory.For(repairMode, bodyModel), consumeInput: plotDir is null));
            watch.Stop();
            var unit = UnitsOption.Parse(parse.GetValue(units));
            Busy.Run(console, "Writing " + outPath, () =>
            {
                TakeFiles.Write(result.Output, outPath, unit, inPath);
                return 0;
            });
            if (parse.GetValue(report) is { } reportPath)
            {
                RepairReportWriter.Write(reportPath, RepairReportWriter.Build(inPath, outPath, result, watch.Elapsed.TotalSeconds), inPath, outPath);
            }
            if (plotDir is not null)
            {
                var files = MotionCurvePlots.Write(take, result.Output, plotDir);
                console.Error.WriteLine($"plots: {files.Count} PNG in {plotDir}");
            }
            var t = result.Totals;
            var ic = CultureInfo.InvariantCulture;
            console.Out.WriteLine(string.Create(ic,
                $"repaired {inPath} -> {outPath} ({result.Mode.ToString().ToLowerInvariant()}): {take.FrameCount} frames, {take.MarkerCount} markers; " +
                $"measured {t.Measured}, filled {t.Filled}, corrected {t.Corrected}, unavailable {t.Unavailable}; " +
                $"{result.Events.Count} events; {watch.Elapsed.TotalSeconds:0.###} s"));
            return ExitCodes.Ok;
        }));
        return command;
    }

    public static BodyModel? LoadModel(string? path)
    {
        if (path is null)
        {
            return null;
        }
        if (!File.Exists(path))
        {
            throw new UsageException($"{path}: model file not found");
        }
        try
        {
            return BodyModel.FromJson(File.ReadAllText(path), path);
        }
        catch (BodyModelException e)
        {
            throw new UsageException(e.Message, e);
        }
    }
}
