using System.CommandLine;
using System.Diagnostics;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Repair;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>bench replay|relay</c>: measured figures printed by a command anyone can run.</summary>
internal static class BenchVerb
{
    public static Command Create(CliConsole console)
    {
        var command = new Command("bench", "Measure throughput and latency; prints its figures.");
        command.Subcommands.Add(CreateReplay(console));
        foreach (var extra in BenchExtensions.Create(console))
        {
            command.Subcommands.Add(extra);
        }
        return command;
    }

    private static Command CreateReplay(CliConsole console)
    {
        var seconds = new Option<double>("--seconds") { Description = "Length of the synthetic take (s).", DefaultValueFactory = _ => 3600 };
        var rate = new Option<double>("--rate") { Description = "Frame rate (Hz).", DefaultValueFactory = _ => 120 };
        var format = new Option<string>("--format") { Description = "File format of input and output: csv, c3d or trc.", DefaultValueFactory = _ => "csv" };
        format.AcceptOnlyFromAmong("csv", "c3d", "trc");
        var mode = ModeOption.Create();
        var keep = new Option<string?>("--dir") { Description = "Folder for the temporary files (default: the system temp folder); they are deleted afterwards." };
        var command = new Command(
            "replay",
            "Replay throughput: write a synthetic corrupted take (default one hour, 120 Hz, 41 markers, Motive CSV), then time " +
            "'repair' on it end to end (read, repair, write) and print the figures.")
        {
            seconds, rate, format, mode, keep,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var ic = CultureInfo.InvariantCulture;
            var ext = "." + parse.GetValue(format);
            var dir = Path.Combine(parse.GetValue(keep) ?? Path.GetTempPath(), "markerrepair-bench-" + Guid.NewGuid().ToString("N")[..8]);
            Directory.CreateDirectory(dir);
            try
            {
                var input = Path.Combine(dir, "input" + ext);
                var output = Path.Combine(dir, "output" + ext);
                var gen = Stopwatch.StartNew();
                var synth = SyntheticCapture.Generate(new SynthOptions
                {
                    Seconds = parse.GetValue(seconds),
                    RateHz = parse.GetValue(rate),
                    Seed = 7,
                    IncludePoses = false,
                });
                TakeFiles.Write(synth.Corrupted, input);
                gen.Stop();
                var size = new FileInfo(input).Length;
                console.Out.WriteLine(string.Create(ic,
                    $"input: {synth.Corrupted.FrameCount} frames x {synth.Corrupted.MarkerCount} markers at {synth.Corrupted.FrameRateHz:0.###} Hz, {size / 1e6:0.0} MB {ext} (made in {gen.Elapsed.TotalSeconds:0.0} s)"));
                var repairMode = ModeOption.Parse(parse.GetValue(mode));
                var options = RepairOptions.Default with { Mode = repairMode };
                var pause0 = GC.GetTotalPauseDuration();
                var gen2 = GC.CollectionCount(2);
                var total = Stopwatch.StartNew();
                var read = Stopwatch.StartNew();
                var take = TakeFiles.Read(input);
                read.Stop();
                var repair = Stopwatch.StartNew();
                var result = TakeRepairer.Repair(take, options, null, RepairStageFactory.For(repairMode, null), consumeInput: true); // as 'repair' without --plots
                repair.Stop();
                var write = Stopwatch.StartNew();
                TakeFiles.Write(result.Output, output, null, input);
                write.Stop();
                total.Stop();
                var perFrameUs = repair.Elapsed.TotalMilliseconds * 1000.0 / Math.Max(1, take.FrameCount);
                console.Out.WriteLine(string.Create(ic, $"read:   {read.Elapsed.TotalSeconds,8:0.000} s"));
                console.Out.WriteLine(string.Create(ic, $"repair: {repair.Elapsed.TotalSeconds,8:0.000} s ({perFrameUs:0.00} us/frame, {repairMode.ToString().ToLowerInvariant()})"));
                console.Out.WriteLine(string.Create(ic, $"write:  {write.Elapsed.TotalSeconds,8:0.000} s"));
                console.Out.WriteLine(string.Create(ic, $"gc:     {(GC.GetTotalPauseDuration() - pause0).TotalSeconds,8:0.000} s paused, {GC.CollectionCount(2) - gen2} full collections"));
                console.Out.WriteLine(string.Create(ic, $"total:  {total.Elapsed.TotalSeconds,8:0.000} s for {take.DurationSeconds:0} s of capture ({take.DurationSeconds / total.Elapsed.TotalSeconds:0}x real time)"));
                return ExitCodes.Ok;
            }
            finally
            {
                Directory.Delete(dir, recursive: true);
            }
        }));
        return command;
    }
}
