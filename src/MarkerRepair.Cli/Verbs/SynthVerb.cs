using System.CommandLine;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>synth -o OUTPUT [--seconds S] [--rate HZ] [--seed N] [--truth TRUTH]</c>: a synthetic capture with ground truth.</summary>
internal static class SynthVerb
{
    public static Command Create(CliConsole console)
    {
        var output = new Option<string>("--output", "-o") { Description = "The corrupted take to write (.csv, .c3d or .trc).", Required = true };
        var seconds = new Option<double>("--seconds") { Description = "Duration in seconds.", DefaultValueFactory = _ => 60 };
        var rate = new Option<double>("--rate") { Description = "Frame rate in Hz.", DefaultValueFactory = _ => 120 };
        var seed = new Option<int>("--seed") { Description = "Random seed; the same seed gives the same take.", DefaultValueFactory = _ => 1 };
        var truth = new Option<string?>("--truth") { Description = "Where to write the clean ground truth (default: OUTPUT with .truth before the extension)." };
        var clean = new Option<bool>("--clean") { Description = "Write the clean take only (no occlusions, jumps or swaps)." };
        var units = UnitsOption.Create();
        var command = new Command(
            "synth",
            "Generate a synthetic full-body capture (13 segments, 41 Motive Baseline-like markers, Y-up, skin-like noise of 0.5 mm) " +
            "walking, reaching and turning, with occlusions of markers and whole segments (0.05 to 2 s), jumps and swaps, and its clean ground truth.")
        {
            output, seconds, rate, seed, truth, clean, units,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var outPath = parse.GetValue(output)!;
            var s = parse.GetValue(seconds);
            var hz = parse.GetValue(rate);
            if (!(s > 0) || s > 24 * 3600)
            {
                throw new UsageException("--seconds must be between 0 and 86400");
            }
            if (!(hz > 0) || hz > 10000)
            {
                throw new UsageException("--rate must be between 0 and 10000 Hz");
            }
            var truthPath = parse.GetValue(truth) ?? TruthPathFor(outPath);
            TakeFiles.FormatOf(outPath);
            TakeFiles.FormatOf(truthPath);
            var unit = UnitsOption.Parse(parse.GetValue(units));
            var result = Busy.Run(console, "Generating", () => SyntheticCapture.Generate(new SynthOptions
            {
                Seconds = s,
                RateHz = hz,
                Seed = parse.GetValue(seed),
                Corrupt = !parse.GetValue(clean),
            }));
            Busy.Run(console, "Writing " + outPath, () =>
            {
                TakeFiles.Write(result.Corrupted, outPath, unit);
                TakeFiles.Write(result.Truth, truthPath, unit);
                return 0;
            });
            var ic = CultureInfo.InvariantCulture;
            console.Error.WriteLine(string.Create(ic,
                $"wrote {outPath} ({result.Corrupted.FrameCount} frames at {hz:0.###} Hz, {result.Corrupted.MarkerCount} markers, {result.Events.Count} corruption events) and truth {truthPath}"));
            return ExitCodes.Ok;
        }));
        return command;
    }

    /// <summary>take.c3d -> take.truth.c3d</summary>
    public static string TruthPathFor(string output)
    {
        var dir = Path.GetDirectoryName(output);
        var name = Path.GetFileNameWithoutExtension(output) + ".truth" + Path.GetExtension(output);
        return string.IsNullOrEmpty(dir) ? name : Path.Combine(dir, name);
    }
}
