using System.Globalization;
using System.Text;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// The header of a Motive CSV file, found by labels and never by line numbers: the key/value first
/// row(s), the ",Type", ",Name", ",ID" and optional ",Parent" rows, the component row (first two
/// cells empty) and the axis row ("Frame,Time (Seconds),X,Y,Z,..."), which ends the header.
/// The delimiter is taken from the axis row: ',' normally, ';' when a spreadsheet in a decimal-comma
/// locale re-saved the file (numbers then may use ',' as decimal separator).
/// </summary>
internal sealed class MotiveCsvHeader
{
    /// <summary>More header lines than this before the axis row means the file is not a Motive CSV.</summary>
    private const int MaxHeaderLines = 1000;

    private MotiveCsvHeader(MotiveHeaderRow axis, byte delimiter)
    {
        Axis = axis;
        Delimiter = delimiter;
    }

    /// <summary>All key/value pairs of the first row(s), in order, values verbatim.</summary>
    public List<KeyValuePair<string, string>> Metadata { get; } = [];

    /// <summary>The line of the first key/value row (1 when absent).</summary>
    public int MetadataLine { get; private set; } = 1;

    /// <summary>The ",Type" row.</summary>
    public MotiveHeaderRow? Type { get; private set; }

    /// <summary>The ",Name" row.</summary>
    public MotiveHeaderRow? Name { get; private set; }

    /// <summary>The ",ID" row.</summary>
    public MotiveHeaderRow? Id { get; private set; }

    /// <summary>The ",Parent" row (skeleton exports).</summary>
    public MotiveHeaderRow? Parent { get; private set; }

    /// <summary>The component row (Rotation / Position / Mean Marker Error / Marker Quality).</summary>
    public MotiveHeaderRow? Component { get; private set; }

    /// <summary>The axis row starting with "Frame".</summary>
    public MotiveHeaderRow Axis { get; }

    /// <summary>The cell delimiter, ',' or ';'.</summary>
    public byte Delimiter { get; }

    /// <summary>True when numbers may use a decimal comma (';'-delimited files).</summary>
    public bool DecimalComma => Delimiter == (byte)';';

    /// <summary>Number of columns, Frame and Time included (trailing empty cells not counted).</summary>
    public int Width { get; private set; }

    /// <summary>The first metadata value for a key (case-insensitive), or null.</summary>
    public string? Get(string key)
    {
        foreach (var pair in Metadata)
        {
            if (pair.Key.Trim().Equals(key, StringComparison.OrdinalIgnoreCase))
            {
                return pair.Value;
            }
        }
        return null;
    }

    /// <summary>Reads header lines up to and including the axis row.</summary>
    /// <exception cref="TakeFormatException">No axis row, data before it, or a file that is not a Motive CSV.</exception>
    public static MotiveCsvHeader Read(Utf8LineReader reader, string path)
    {
        var raw = new List<(int Line, byte[] Bytes)>();
        while (reader.TryReadLine(out var line))
        {
            if (IsAxisRow(line, out var delimiter))
            {
                var header = new MotiveCsvHeader(new MotiveHeaderRow(reader.LineNumber, TextCells.Split(line, delimiter)), delimiter);
                header.Classify(raw, path);
                return header;
            }
            if (StartsWithNumber(line))
            {
                throw new TakeFormatException(path, Location(reader.LineNumber),
                    "data row before the axis row: expected a row starting with \"Frame,Time (Seconds)\" (Motive CSV header)");
            }
            if (raw.Count >= MaxHeaderLines)
            {
                throw new TakeFormatException(path, Location(reader.LineNumber),
                    $"no axis row (\"Frame,Time (Seconds),X,Y,Z,...\") in the first {MaxHeaderLines} lines: not a Motive CSV export");
            }
            raw.Add((reader.LineNumber, line.ToArray()));
        }
        throw new TakeFormatException(path, Location(reader.NextLineNumber),
            "end of file before the axis row (\"Frame,Time (Seconds),X,Y,Z,...\"): truncated or not a Motive CSV export");
    }

    /// <summary>"line N".</summary>
    public static string Location(int line) => string.Create(CultureInfo.InvariantCulture, $"line {line}");

    /// <summary>"line N, column C" (C 1-based).</summary>
    public static string Location(int line, int column) =>
        string.Create(CultureInfo.InvariantCulture, $"line {line}, column {column + 1}");

    private void Classify(List<(int Line, byte[] Bytes)> raw, string path)
    {
        foreach (var (lineNumber, bytes) in raw)
        {
            var cells = TextCells.Split(bytes, Delimiter);
            var row = new MotiveHeaderRow(lineNumber, cells);
            var last = row.LastNonBlank();
            if (last < 0)
            {
                continue;
            }
            var first = cells[0].Trim();
            var label = cells.Count > 1 ? cells[1].Trim() : string.Empty;
            if (first.Length > 0)
            {
                if (Type is null)
                {
                    AddMetadata(row);
                }
                continue;
            }
            if (label.Equals(MotiveCsvLabels.TypeRow, StringComparison.OrdinalIgnoreCase))
            {
                Type ??= row;
            }
            else if (label.Equals(MotiveCsvLabels.NameRow, StringComparison.OrdinalIgnoreCase))
            {
                Name ??= row;
            }
            else if (label.Equals(MotiveCsvLabels.IdRow, StringComparison.OrdinalIgnoreCase))
            {
                Id ??= row;
            }
            else if (label.Equals(MotiveCsvLabels.ParentRow, StringComparison.OrdinalIgnoreCase))
            {
                Parent ??= row;
            }
            else if (label.Length == 0 && Type is not null)
            {
                Component ??= row;
            }
        }

        Width = Math.Max(2, Math.Max(Type?.LastNonBlank() ?? -1, Axis.LastNonBlank()) + 1);
        if (Width > 2)
        {
            if (Type is null)
            {
                throw new TakeFormatException(path, Location(Axis.Line), "the header has no \",Type\" row before the axis row");
            }
            if (Name is null)
            {
                throw new TakeFormatException(path, Location(Axis.Line), "the header has no \",Name\" row before the axis row");
            }
            if (Component is null)
            {
                throw new TakeFormatException(path, Location(Axis.Line),
                    "the header has no component row (Rotation / Position / ...) before the axis row");
            }
        }
    }

    private void AddMetadata(MotiveHeaderRow row)
    {
        if (Metadata.Count == 0)
        {
            MetadataLine = row.Line;
        }
        var cells = row.Cells;
        for (var i = 0; i < cells.Count; i += 2)
        {
            var key = cells[i];
            var value = i + 1 < cells.Count ? cells[i + 1] : string.Empty;
            if (key.Trim().Length == 0 && value.Trim().Length == 0)
            {
                continue; // trailing commas
            }
            Metadata.Add(new KeyValuePair<string, string>(key.Trim(), value));
        }
    }

    private static bool IsAxisRow(ReadOnlySpan<byte> line, out byte delimiter)
    {
        delimiter = (byte)',';
        var s = TextCells.Trim(line);
        var quoted = s.Length > 0 && s[0] == (byte)'"';
        if (quoted)
        {
            s = s[1..];
        }
        if (s.Length < 5 || !Ascii.EqualsIgnoreCase(s[..5], "Frame"u8))
        {
            return false;
        }
        s = s[5..];
        if (quoted && s.Length > 0 && s[0] == (byte)'"')
        {
            s = s[1..];
        }
        s = TextCells.Trim(s);
        if (s.Length == 0)
        {
            return true;
        }
        if (s[0] == (byte)',' || s[0] == (byte)';')
        {
            delimiter = s[0];
            return true;
        }
        return false;
    }

    private static bool StartsWithNumber(ReadOnlySpan<byte> line)
    {
        var end = line.IndexOfAny((byte)',', (byte)';');
        var first = TextCells.Trim(end < 0 ? line : line[..end]);
        if (first.Length > 0 && first[0] == (byte)'"')
        {
            first = first.Trim((byte)'"');
        }
        return first.Length > 0 && TextCells.TryParseDouble(first, decimalComma: false, out _);
    }
}
