using System.CommandLine;
using System.Globalization;
using System.Text;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Core.Model;
using MarkerRepair.Takes;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>calibrate INPUT -o MODEL.json [--segments N]</c>: the body model from a take.</summary>
internal static class CalibrateVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "A range-of-motion take (or any take): .csv, .c3d or .trc." };
        var output = new Option<string>("--output", "-o") { Description = "The model file to write (JSON, versioned, editable by hand).", Required = true };
        var segments = new Option<int?>("--segments") { Description = "Number of rigid groups (default: found from the data)." };
        var command = new Command(
            "calibrate",
            "Segment the markers into rigid groups (the groups whose inter-marker distances vary least), build each marker's position " +
            "in its segment, estimate joint centres between adjacent segments (SCoRE) and derive the skeleton tree and bone lengths.")
        {
            input, output, segments,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var inPath = parse.GetValue(input)!;
            var outPath = parse.GetValue(output)!;
            if (parse.GetValue(segments) is { } n && n < 1)
            {
                throw new UsageException("--segments must be at least 1");
            }
            var take = Busy.Run(console, "Reading " + inPath, () => TakeFiles.Read(inPath));
            BodyModel model;
            try
            {
                model = Busy.Run(console, "Calibrating", () => BodyModel.Calibrate(take, new CalibrationOptions { Segments = parse.GetValue(segments) }));
            }
            catch (ArgumentException e)
            {
                throw new UsageException($"{inPath}: {e.Message}", e);
            }
            catch (BodyModelException e)
            {
                // The take gives no model (a frame or two, no marker ever seen together with another): bad input.
                throw new UsageException($"{inPath}: no body model can be calibrated from this take ({e.Message})", e);
            }
            var json = model.ToJson();
            AtomicFile.Write(outPath, s => s.Write(Encoding.UTF8.GetBytes(json)), inPath);
            var ic = CultureInfo.InvariantCulture;
            console.Out.WriteLine(string.Create(ic, $"wrote {outPath}: {model.Segments.Count} segments, {model.Joints.Count} joints, {model.Bones.Count} bones"));
            foreach (var s in model.Segments)
            {
                console.Out.WriteLine(string.Create(ic, $"  {s.Name}: {string.Join(", ", s.Markers.Select(m => m.Name))}"));
            }
            return ExitCodes.Ok;
        }));
        return command;
    }
}
