using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.MotiveCsv;
using MarkerRepair.Takes.Trc;

namespace MarkerRepair.Takes;

/// <summary>
/// Reads and writes takes by file extension: <c>.csv</c> (Motive CSV export), <c>.c3d</c>, <c>.trc</c>.
/// Writes are atomic (temporary file, then rename) and never overwrite an input.
/// </summary>
public static class TakeFiles
{
    /// <summary>The extensions this library reads and writes.</summary>
    public static IReadOnlyList<string> Extensions { get; } = [".csv", ".c3d", ".trc"];

    /// <summary>The format of a path by its extension.</summary>
    /// <exception cref="TakeFormatException">For <c>.tak</c> (Motive's closed format) and unknown extensions.</exception>
    public static TakeFormat FormatOf(string path)
    {
        var ext = Path.GetExtension(path).ToUpperInvariant();
        return ext switch
        {
            ".CSV" => TakeFormat.MotiveCsv,
            ".C3D" => TakeFormat.C3d,
            ".TRC" => TakeFormat.Trc,
            ".TAK" => throw new TakeFormatException(path, string.Empty,
                ".tak is Motive's closed binary take format: nothing outside Motive can read or write it. " +
                "Open the take in Motive and export it: File > Export Tracking Data, choose CSV (Motive CSV, any length unit) " +
                "or C3D, then give MarkerRepair the exported .csv or .c3d file (and write .csv, .c3d or .trc)."),
            _ => throw new TakeFormatException(path, string.Empty,
                $"unknown take format '{Path.GetExtension(path)}': use .csv (Motive CSV export), .c3d or .trc"),
        };
    }

    /// <summary>Reads a take; errors name the file and the line, byte offset or parameter.</summary>
    public static Take Read(string path)
    {
        var format = FormatOf(path);
        if (!File.Exists(path))
        {
            throw new TakeFormatException(path, string.Empty, "file not found");
        }
        return format switch
        {
            TakeFormat.MotiveCsv => MotiveCsvFile.Read(path),
            TakeFormat.C3d => C3dFile.Read(path),
            TakeFormat.Trc => TrcFile.Read(path),
            _ => throw new TakeFormatException(path, string.Empty, "unsupported format"),
        };
    }

    /// <summary>Writes a take in the format of <paramref name="path"/>'s extension, atomically.</summary>
    /// <param name="take">The take.</param>
    /// <param name="path">Destination; its extension picks the format.</param>
    /// <param name="units">Length unit of the file; null keeps the take's source unit.</param>
    /// <param name="inputPaths">Inputs of the job, which must not be overwritten.</param>
    public static void Write(Take take, string path, LengthUnit? units = null, params string[] inputPaths)
    {
        ArgumentNullException.ThrowIfNull(take);
        var format = FormatOf(path);
        AtomicFile.Write(path, stream =>
        {
            switch (format)
            {
                case TakeFormat.MotiveCsv:
                    MotiveCsvFile.Write(take, stream, new MotiveCsvWriteOptions { Units = units });
                    break;
                case TakeFormat.C3d:
                    C3dFile.Write(take, stream, new C3dWriteOptions { Units = units });
                    break;
                case TakeFormat.Trc:
                    TrcFile.Write(take, stream, new TrcWriteOptions { Units = units });
                    break;
                default:
                    throw new TakeFormatException(path, string.Empty, "unsupported format");
            }
        }, inputPaths);
    }
}
