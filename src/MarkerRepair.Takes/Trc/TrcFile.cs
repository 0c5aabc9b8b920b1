using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.Trc;

/// <summary>
/// TRC marker files (OpenSim, Motion Analysis: "PathFileType 4 (X/Y/Z)"), read and written.
/// <para>Reading: the PathFileType line, the header keys and values (DataRate, CameraRate,
/// NumFrames, NumMarkers, Units, OrigDataRate, OrigDataStartFrame, OrigNumFrames; all kept in
/// <see cref="Take.Metadata"/>), the "Frame# Time names" row, the "X1 Y1 Z1" row, an optional blank
/// line, then tab-separated rows; LF or CRLF. Blank cells and NaN are missing samples. Coordinates
/// are converted from Units (mm, cm, m) to metres; the rate is DataRate; the first frame is the first
/// row's Frame#; axes are left as written (OpenSim convention: Y-up, so <see cref="Take.UpAxis"/>
/// is <see cref="UpAxis.Y"/>). Fewer rows than NumFrames is reported as a truncated file.</para>
/// <para>Writing: see <see cref="Write"/>. Static and thread-safe; each call works on its own stream.</para>
/// </summary>
public static class TrcFile
{
    /// <summary>The <see cref="Take.SourceFormat"/> of takes read here.</summary>
    public const string FormatName = "trc";

    /// <summary>Reads a TRC file.</summary>
    /// <param name="path">The file.</param>
    /// <returns>The take, positions in metres.</returns>
    /// <exception cref="TakeFormatException">The file is not a well-formed TRC; the message names the
    /// file, the line (1-based) and where useful the column.</exception>
    public static Take Read(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.Read, 1 << 16, FileOptions.SequentialScan);
        return Read(stream, path);
    }

    /// <summary>Reads a TRC from a stream (read to its end, not disposed).</summary>
    /// <param name="stream">The UTF-8 text.</param>
    /// <param name="nameForErrors">The file name used in error messages ("&lt;stream&gt;" when empty).</param>
    /// <returns>The take, positions in metres.</returns>
    /// <exception cref="TakeFormatException">The text is not a well-formed TRC.</exception>
    public static Take Read(Stream stream, string nameForErrors)
    {
        ArgumentNullException.ThrowIfNull(stream);
        return TrcReader.Read(stream, string.IsNullOrEmpty(nameForErrors) ? "<stream>" : nameForErrors);
    }

    /// <summary>
    /// Writes a take as a tab-separated TRC: the standard five header lines (DataRate and CameraRate
    /// the take's rate, NumFrames, NumMarkers, Units; FileName, CameraRate and the Orig* values kept
    /// from the take's metadata where present), a blank line, then one row per frame: Frame#, time in
    /// seconds from the first frame, and X, Y, Z per marker with six decimals in
    /// <see cref="TrcWriteOptions.Units"/> (default: the take's <see cref="Take.SourceUnit"/>).
    /// A missing sample is written as blank cells, never NaN. Only markers are written (TRC has no
    /// rigid bodies). LF line ends. The stream is not disposed.
    /// </summary>
    /// <param name="take">The take (metres).</param>
    /// <param name="stream">Destination.</param>
    /// <param name="options">Units; null for defaults.</param>
    /// <exception cref="ArgumentException">A marker name holds a tab or line break.</exception>
    public static void Write(Take take, Stream stream, TrcWriteOptions? options = null) => TrcWriter.Write(take, stream, options);
}
