using System.CommandLine;
using System.Globalization;
using System.Text.Json;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>info INPUT [--json]</c>: format, rate, frames, duration, markers, units and per-marker gaps.</summary>
internal static class InfoVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "A take: .csv (Motive CSV export), .c3d or .trc." };
        var json = new Option<bool>("--json") { Description = "Print JSON instead of a table." };
        var command = new Command("info", "Describe a take: format, rate, frames, duration, markers, units and per-marker gap statistics.")
        {
            input,
            json,
        };
        command.SetAction(parse => VerbRunner.Run(console, () => Execute(console, parse.GetValue(input)!, parse.GetValue(json))));
        return command;
    }

    private static int Execute(CliConsole console, string path, bool asJson)
    {
        var take = Busy.Run(console, "Reading " + path, () => TakeFiles.Read(path));
        var gaps = MarkerGapStatistics.Of(take);
        var ic = CultureInfo.InvariantCulture;
        if (asJson)
        {
            var doc = new
            {
                file = path,
                format = take.SourceFormat,
                frameRateHz = take.FrameRateHz,
                firstFrame = take.FirstFrame,
                frames = take.FrameCount,
                durationSeconds = take.DurationSeconds,
                markers = take.MarkerCount,
                units = LengthUnits.Symbol(take.SourceUnit),
                upAxis = take.UpAxis.ToString(),
                rigidBodies = take.RigidBodies.Select(r => new { name = r.Name, kind = r.Kind.ToString(), markers = r.Markers.Count }).ToArray(),
                missingFraction = gaps.Length == 0 ? 0 : gaps.Average(g => g.MissingFraction),
                markerStats = gaps.Select(g => new
                {
                    name = g.Marker,
                    missingFrames = g.MissingFrames,
                    gaps = g.Gaps,
                    interiorGaps = g.InteriorGaps,
                    longestGapFrames = g.LongestGapFrames,
                    percentMissing = 100 * g.MissingFraction,
                }).ToArray(),
            };
            console.Out.WriteLine(JsonSerializer.Serialize(doc, JsonOptions.Indented));
            return ExitCodes.Ok;
        }
        console.Out.WriteLine(string.Create(ic, $"file:       {path}"));
        console.Out.WriteLine(string.Create(ic, $"format:     {take.SourceFormat}"));
        console.Out.WriteLine(string.Create(ic, $"rate:       {take.FrameRateHz:0.###} Hz"));
        console.Out.WriteLine(string.Create(ic, $"frames:     {take.FrameCount} (first frame {take.FirstFrame})"));
        console.Out.WriteLine(string.Create(ic, $"duration:   {take.DurationSeconds:0.###} s"));
        console.Out.WriteLine(string.Create(ic, $"markers:    {take.MarkerCount}"));
        console.Out.WriteLine(string.Create(ic, $"units:      {LengthUnits.Symbol(take.SourceUnit)} in the file (held in metres)"));
        console.Out.WriteLine(string.Create(ic, $"up axis:    {take.UpAxis}"));
        if (take.RigidBodies.Count > 0)
        {
            console.Out.WriteLine(string.Create(ic, $"bodies:     {take.RigidBodies.Count} ({string.Join(", ", take.RigidBodies.Select(r => r.Name))})"));
        }
        var total = gaps.Length == 0 ? 0 : gaps.Average(g => g.MissingFraction);
        console.Out.WriteLine(string.Create(ic, $"missing:    {100 * total:0.00}% of samples, {gaps.Count(g => g.Gaps > 0)} markers with gaps"));
        if (gaps.Length > 0)
        {
            var width = Math.Max(6, gaps.Max(g => g.Marker.Length));
            console.Out.WriteLine();
            console.Out.WriteLine(string.Create(ic, $"{"marker".PadRight(width)}  {"gaps",6}  {"longest",8}  {"missing",8}"));
            foreach (var g in gaps)
            {
                console.Out.WriteLine(string.Create(ic, $"{g.Marker.PadRight(width)}  {g.Gaps,6}  {g.LongestGapFrames,8}  {100 * g.MissingFraction,7:0.00}%"));
            }
        }
        return ExitCodes.Ok;
    }
}
