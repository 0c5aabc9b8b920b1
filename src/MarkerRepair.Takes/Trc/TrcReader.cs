using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.Trc;

/// <summary>
/// Reads a TRC file ("PathFileType 4 (X/Y/Z)"): line 1 PathFileType, line 2 the header keys,
/// line 3 their values, line 4 "Frame# Time name..." (each name over its three columns), line 5
/// "X1 Y1 Z1 ...", an optional blank line, then tab-separated rows. Blank cells and NaN are missing.
/// Data rows are parsed in place as UTF-8 spans (no allocation per row).
/// </summary>
internal sealed class TrcReader
{
    private const byte Tab = (byte)'\t';

    private readonly string _path;
    private readonly Utf8LineReader _lines;
    private readonly List<KeyValuePair<string, string>> _metadata = [];
    private readonly List<string> _names = [];
    private double[] _row = [];
    private int _width;
    private int _headerValuesLine;

    private TrcReader(Stream stream, string path)
    {
        _path = path;
        _lines = new Utf8LineReader(stream, quotedRecords: false);
    }

    /// <summary>Reads the whole stream.</summary>
    /// <exception cref="TakeFormatException">Anything that is not a well-formed TRC file.</exception>
    public static Take Read(Stream stream, string path) => new TrcReader(stream, path).ReadAll();

    private static string Location(int line) => string.Create(CultureInfo.InvariantCulture, $"line {line}");

    private static string Location(int line, int column) => string.Create(CultureInfo.InvariantCulture, $"line {line}, column {column + 1}");

    private Take ReadAll()
    {
        ReadHeader();
        var rate = Rate();
        var unit = Unit();
        var scale = UnitScale.UnitsPerMetre(unit);
        var expected = StatedInt(TrcLabels.NumFrames);
        var stated = StatedInt(TrcLabels.NumMarkers);
        if (stated is int n && n != _names.Count)
        {
            throw new TakeFormatException(_path, Location(_headerValuesLine),
                string.Create(CultureInfo.InvariantCulture, $"NumMarkers is {n} but the marker name row lists {_names.Count} markers"));
        }
        _width = 2 + 3 * _names.Count;
        _row = new double[_width];

        Take? take = null;
        var count = 0;
        while (_lines.TryReadLine(out var line))
        {
            if (TextCells.IsBlank(line))
            {
                continue;
            }
            var frameNumber = ParseRow(line, _lines.LineNumber);
            if (take is null)
            {
                take = Create(rate, unit, frameNumber,
                    FrameCapacity.Initial(_lines.BytesRemaining, _width, expected, line.Length, _names.Count));
            }
            else if (count == take.FrameCount)
            {
                var grown = FrameCapacity.Grow(count, take.MarkerCount);
                if (grown < 0)
                {
                    throw new TakeFormatException(_path, Location(_lines.LineNumber), "too many frames for one take");
                }
                take = TakeResizer.Resize(take, grown);
            }
            Scatter(take, count, scale);
            count++;
        }
        if (expected is int e && count < e)
        {
            throw new TakeFormatException(_path, Location(_lines.NextLineNumber),
                string.Create(CultureInfo.InvariantCulture,
                    $"the file ends after {count} data rows but its header says NumFrames {e}: the file is truncated"));
        }
        take ??= Create(rate, unit, 0, 0);
        return count == take.FrameCount ? take : TakeResizer.Resize(take, count);
    }

    private List<string> NextHeaderLine(string expected)
    {
        if (!_lines.TryReadLine(out var line))
        {
            throw new TakeFormatException(_path, Location(_lines.NextLineNumber),
                $"end of file in the TRC header (expected {expected}): truncated or not a TRC file");
        }
        return TextCells.Split(line, Tab);
    }

    private void ReadHeader()
    {
        var first = NextHeaderLine("the PathFileType line");
        if (!first[0].Trim().Equals(TrcLabels.PathFileType, StringComparison.OrdinalIgnoreCase))
        {
            throw new TakeFormatException(_path, Location(_lines.LineNumber),
                $"not a TRC file: the first line starts with '{Short(first[0])}' instead of PathFileType");
        }
        _metadata.Add(new(TrcLabels.PathFileType, Cell(first, 1)));
        _metadata.Add(new(TrcLabels.PathFileTypeFormatKey, Cell(first, 2)));
        _metadata.Add(new(TrcLabels.FileName, Cell(first, 3)));

        var keys = NextHeaderLine("the DataRate ... header keys");
        var keysLine = _lines.LineNumber;
        if (!keys[0].Trim().Equals(TrcLabels.DataRate, StringComparison.OrdinalIgnoreCase) && !ContainsKey(keys, TrcLabels.DataRate))
        {
            throw new TakeFormatException(_path, Location(keysLine), "the second line must hold the header keys (DataRate, CameraRate, NumFrames, ...)");
        }
        var values = NextHeaderLine("the header values");
        _headerValuesLine = _lines.LineNumber;
        for (var i = 0; i < keys.Count; i++)
        {
            var key = keys[i].Trim();
            if (key.Length > 0)
            {
                _metadata.Add(new(key, Cell(values, i).Trim()));
            }
        }

        var names = NextHeaderLine("the Frame# Time marker-name row");
        var namesLine = _lines.LineNumber;
        if (!names[0].Trim().StartsWith("Frame", StringComparison.OrdinalIgnoreCase))
        {
            throw new TakeFormatException(_path, Location(namesLine),
                $"expected the marker name row starting with Frame#, found '{Short(names[0])}'");
        }
        var last = names.Count - 1;
        while (last >= 2 && names[last].Trim().Length == 0)
        {
            last--;
        }
        for (var c = 2; c <= last; c++)
        {
            var text = names[c].Trim();
            var isNameColumn = (c - 2) % 3 == 0;
            if (isNameColumn)
            {
                if (text.Length == 0)
                {
                    throw new TakeFormatException(_path, Location(namesLine, c),
                        string.Create(CultureInfo.InvariantCulture, $"marker {_names.Count + 1} has no name"));
                }
                _names.Add(text);
            }
            else if (text.Length > 0)
            {
                throw new TakeFormatException(_path, Location(namesLine, c),
                    $"marker name '{Short(text)}' is not over the X column of its three (each name is followed by two empty cells)");
            }
        }

        var axes = NextHeaderLine("the X1 Y1 Z1 row");
        var axesLine = _lines.LineNumber;
        if (Cell(axes, 0).Trim().Length > 0 || (_names.Count > 0 && !Cell(axes, 2).Trim().StartsWith('X')))
        {
            throw new TakeFormatException(_path, Location(axesLine),
                "expected the coordinate row (two empty cells, then X1 Y1 Z1 ...) after the marker names");
        }
    }

    private static bool ContainsKey(List<string> cells, string key)
    {
        foreach (var c in cells)
        {
            if (c.Trim().Equals(key, StringComparison.OrdinalIgnoreCase))
            {
                return true;
            }
        }
        return false;
    }

    private static string Cell(List<string> cells, int i) => i < cells.Count ? cells[i] : string.Empty;

    private static string Short(string text) => text.Length > 40 ? text[..40] + "..." : text;

    private string? Stated(string key)
    {
        foreach (var pair in _metadata)
        {
            if (pair.Key.Equals(key, StringComparison.OrdinalIgnoreCase))
            {
                return pair.Value;
            }
        }
        return null;
    }

    private int? StatedInt(string key)
    {
        var text = Stated(key);
        if (string.IsNullOrWhiteSpace(text))
        {
            return null;
        }
        if (!int.TryParse(text, NumberStyles.Integer, CultureInfo.InvariantCulture, out var value) || value < 0)
        {
            throw new TakeFormatException(_path, Location(_headerValuesLine), $"{key} '{Short(text)}' is not a count");
        }
        return value;
    }

    private double Rate()
    {
        foreach (var key in (ReadOnlySpan<string>)[TrcLabels.DataRate, TrcLabels.CameraRate])
        {
            var text = Stated(key);
            if (string.IsNullOrWhiteSpace(text))
            {
                continue;
            }
            if (!double.TryParse(text, NumberStyles.Float, CultureInfo.InvariantCulture, out var rate) || !(rate > 0) || !double.IsFinite(rate))
            {
                throw new TakeFormatException(_path, Location(_headerValuesLine), $"{key} '{Short(text)}' is not a positive frame rate");
            }
            return rate;
        }
        throw new TakeFormatException(_path, Location(_headerValuesLine), "no DataRate or CameraRate in the header");
    }

    private LengthUnit Unit()
    {
        var text = Stated(TrcLabels.Units);
        if (string.IsNullOrWhiteSpace(text))
        {
            throw new TakeFormatException(_path, Location(_headerValuesLine), "no Units in the header (mm, cm or m)");
        }
        if (!LengthUnits.TryParse(text, out var unit))
        {
            throw new TakeFormatException(_path, Location(_headerValuesLine), $"unknown Units '{Short(text)}' (expected mm, cm or m)");
        }
        return unit;
    }

    private int ParseRow(ReadOnlySpan<byte> line, int lineNumber)
    {
        var cells = new CellCursor(line, Tab);
        var row = _row;
        var c = 0;
        var frameNumber = 0;
        while (true)
        {
            if (c >= 2 && c < _width && cells.TryNextNumber(decimalComma: false, out var number))
            {
                row[c] = number; // the hot path: an empty cell or a plain number
                c++;
                continue;
            }
            if (!cells.TryNext(out var cell))
            {
                break;
            }
            if (c >= _width)
            {
                if (!TextCells.IsBlank(cell))
                {
                    throw new TakeFormatException(_path, Location(lineNumber, c),
                        string.Create(CultureInfo.InvariantCulture,
                            $"value '{TextCells.Excerpt(cell)}' beyond the {_width} columns of the header ({_names.Count} markers): the columns do not line up"));
                }
            }
            else if (c >= 2)
            {
                row[c] = ParseValue(cell, lineNumber, c);
            }
            else if (c == 0)
            {
                if (!TextCells.TryParseInt(cell, out frameNumber))
                {
                    throw new TakeFormatException(_path, Location(lineNumber, c) + " (Frame#)", $"'{TextCells.Excerpt(cell)}' is not a frame number");
                }
            }
            else if (!TextCells.IsBlank(cell) && !TextCells.TryParseDouble(TextCells.Trim(cell), decimalComma: false, out _))
            {
                throw new TakeFormatException(_path, Location(lineNumber, c) + " (Time)", $"'{TextCells.Excerpt(cell)}' is not a number");
            }
            c++;
        }
        if (c < _width)
        {
            throw new TakeFormatException(_path, Location(lineNumber),
                string.Create(CultureInfo.InvariantCulture,
                    $"the row has {c} columns but the header has {_width} ({_names.Count} markers): the columns do not line up (or the file is truncated)"));
        }
        return frameNumber;
    }

    private double ParseValue(ReadOnlySpan<byte> cell, int lineNumber, int column)
    {
        if (cell.IsEmpty)
        {
            return double.NaN;
        }
        if (TextCells.TryParseDouble(cell, decimalComma: false, out var value))
        {
            return value;
        }
        var trimmed = TextCells.Trim(cell);
        if (trimmed.IsEmpty)
        {
            return double.NaN;
        }
        if (TextCells.TryParseDouble(trimmed, decimalComma: false, out value))
        {
            return value; // includes "NaN", read as missing
        }
        var marker = (column - 2) / 3;
        var axis = "XYZ"[(column - 2) % 3];
        throw new TakeFormatException(_path, $"{Location(lineNumber, column)} (marker '{_names[marker]}' {axis})",
            $"'{TextCells.Excerpt(cell)}' is not a number");
    }

    private void Scatter(Take take, int frame, double scale)
    {
        var row = _row;
        var positions = take.Positions;
        var markers = take.MarkerCount;
        var baseIndex = frame * markers;
        for (var m = 0; m < markers; m++)
        {
            var x = row[2 + 3 * m];
            var y = row[3 + 3 * m];
            var z = row[4 + 3 * m];
            if (double.IsFinite(x) && double.IsFinite(y) && double.IsFinite(z))
            {
                positions[baseIndex + m] = new Vec3(x / scale, y / scale, z / scale);
            }
        }
    }

    private Take Create(double rate, LengthUnit unit, int firstFrame, int frames)
    {
        var take = new Take(rate, firstFrame, _names, frames)
        {
            SourceUnit = unit,
            UpAxis = UpAxis.Y,
            SourceFormat = TrcFile.FormatName,
        };
        take.Metadata.AddRange(_metadata);
        return take;
    }
}
