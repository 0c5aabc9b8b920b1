using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// OptiTrack Motive CSV exports (Format Version 1.23 and the earlier layouts with the same header
/// rows), read and written.
/// <para>Reading: header rows are found by their labels (",Type", ",Name", ",ID", ",Parent", the
/// component row, the "Frame,Time (Seconds)" axis row), never by line number; a UTF-8 BOM, CRLF
/// or LF, quoted cells and trailing empty cells (a spreadsheet's re-save) are accepted. "Marker"
/// columns become the take's markers (names such as "Asset:Marker" or "Unlabeled 1036" and the ID
/// text kept verbatim); "Rigid Body" and "Bone" columns become <see cref="Take.RigidBodies"/>
/// (quaternion X, Y, Z, W; Euler exports are refused with a clear error), with their "Rigid Body
/// Marker" / "Bone Marker" columns attached. Positions and mean marker errors are converted from the
/// file's Length Units (Meters, Centimeters, Millimeters; Meters when absent) to metres; empty cells
/// are missing samples. The rate is Export Frame Rate (else Capture Frame Rate); the first frame is
/// the Frame column's first value; axes are left as exported (Motive: Y-up, right-handed, so
/// <see cref="Take.UpAxis"/> is <see cref="UpAxis.Y"/>). Every pair of the first row is kept in
/// <see cref="Take.Metadata"/> in order; Capture Start Time stays text. A file with fewer data rows
/// than its "Total Exported Frames" is reported as truncated.</para>
/// <para>Writing: Motive's own layout, Format Version 1.23 (see <see cref="Write"/>).</para>
/// <para>Static and thread-safe; each call works on its own stream.</para>
/// </summary>
public static class MotiveCsvFile
{
    /// <summary>The <see cref="Take.SourceFormat"/> of takes read here.</summary>
    public const string FormatName = "motive-csv";

    /// <summary>Reads a Motive CSV file.</summary>
    /// <param name="path">The file.</param>
    /// <returns>The take, positions in metres.</returns>
    /// <exception cref="TakeFormatException">The file is not a well-formed Motive CSV export; the
    /// message names the file, the line (1-based) and where useful the column.</exception>
    public static Take Read(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.Read, 1 << 16, FileOptions.SequentialScan);
        return Read(stream, path);
    }

    /// <summary>Reads a Motive CSV export from a stream (read to its end, not disposed).</summary>
    /// <param name="stream">The UTF-8 text.</param>
    /// <param name="nameForErrors">The file name used in error messages ("&lt;stream&gt;" when empty).</param>
    /// <returns>The take, positions in metres.</returns>
    /// <exception cref="TakeFormatException">The text is not a well-formed Motive CSV export.</exception>
    public static Take Read(Stream stream, string nameForErrors)
    {
        ArgumentNullException.ThrowIfNull(stream);
        return MotiveCsvReader.Read(stream, string.IsNullOrEmpty(nameForErrors) ? "<stream>" : nameForErrors);
    }

    /// <summary>
    /// Writes a take in Motive's CSV layout, Format Version 1.23: the first row of key/value pairs
    /// (Take Name, Take Notes, Capture Start Time, Capture Start Frame, Total Frames in Take and
    /// Coordinate Space kept from the take's metadata where present; frame rates, Total Exported
    /// Frames, Rotation Type Quaternion and Length Units from the take), a blank line, the Type,
    /// Name, ID rows (a Parent row only when a bone has a parent), the component row and the axis
    /// row "Frame,Time (Seconds),X,Y,Z,...", then one row per frame: frame number, time in seconds
    /// from the first frame and values with six decimals in <see cref="MotiveCsvWriteOptions.Units"/>
    /// (default: the take's <see cref="Take.SourceUnit"/>); missing samples are empty cells. Rigid
    /// bodies and bones come first, each followed by its markers, then the markers, as Motive orders
    /// them. Per-sample residuals and provenance are not part of the format and are not written.
    /// The stream is not disposed.
    /// </summary>
    /// <param name="take">The take (metres).</param>
    /// <param name="stream">Destination.</param>
    /// <param name="options">Units; null for defaults.</param>
    public static void Write(Take take, Stream stream, MotiveCsvWriteOptions? options = null) =>
        MotiveCsvWriter.Write(take, stream, options);
}
