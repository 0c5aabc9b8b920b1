using System.CommandLine;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>convert INPUT OUTPUT [--units mm|m]</c>: between Motive CSV, C3D and TRC by extension.</summary>
internal static class ConvertVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "The take to read: .csv (Motive CSV), .c3d or .trc." };
        var output = new Argument<string>("OUTPUT") { Description = "The file to write; its extension picks the format." };
        var units = UnitsOption.Create();
        var command = new Command("convert", "Convert a take between Motive CSV, C3D and TRC (chosen by extension). Writes atomically; never overwrites the input.")
        {
            input,
            output,
            units,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var inPath = parse.GetValue(input)!;
            var outPath = parse.GetValue(output)!;
            var unit = UnitsOption.Parse(parse.GetValue(units));
            var take = Busy.Run(console, "Reading " + inPath, () => TakeFiles.Read(inPath));
            TakeFiles.FormatOf(outPath);
            Busy.Run(console, "Writing " + outPath, () =>
            {
                TakeFiles.Write(take, outPath, unit, inPath);
                return 0;
            });
            console.Error.WriteLine($"wrote {outPath}: {take.FrameCount} frames, {take.MarkerCount} markers, {LengthUnits.Symbol(unit ?? take.SourceUnit)}");
            return ExitCodes.Ok;
        }));
        return command;
    }
}
