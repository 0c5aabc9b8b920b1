using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// Reads a Motive CSV export into a <see cref="Take"/>. The header is parsed once into a
/// <see cref="MotiveCsvLayout"/>; data rows are then read line by line as UTF-8 spans, each cell
/// parsed in place into a reused row array and scattered into the take (no allocation per row).
/// The take is allocated for "Total Exported Frames" rows (or an estimate from the file size) and
/// only copied when the file disagrees.
/// </summary>
internal sealed class MotiveCsvReader
{
    private readonly string _path;
    private readonly Utf8LineReader _lines;
    private readonly MotiveCsvHeader _header;
    private readonly MotiveCsvLayout _layout;
    private readonly byte _delimiter;
    private readonly bool _decimalComma;
    private readonly int _width;
    private readonly bool[] _parsed;
    private readonly double[] _row;
    private readonly int[] _markerColumns;
    private readonly double _unitsPerMetre;

    private MotiveCsvReader(Stream stream, string path)
    {
        _path = path;
        _lines = new Utf8LineReader(stream, quotedRecords: true);
        _header = MotiveCsvHeader.Read(_lines, path);
        _layout = MotiveCsvLayout.Build(_header, path);
        _delimiter = _header.Delimiter;
        _decimalComma = _header.DecimalComma;
        _width = _header.Width;
        _parsed = _layout.Parsed;
        _row = new double[_width];
        _markerColumns = new int[_layout.Markers.Count * 3];
        for (var m = 0; m < _layout.Markers.Count; m++)
        {
            var g = _layout.Markers[m];
            _markerColumns[3 * m] = g[MotiveComponentSlot.PositionX];
            _markerColumns[3 * m + 1] = g[MotiveComponentSlot.PositionY];
            _markerColumns[3 * m + 2] = g[MotiveComponentSlot.PositionZ];
        }
        SourceUnit = ReadUnit();
        _unitsPerMetre = UnitScale.UnitsPerMetre(SourceUnit);
        FrameRateHz = ReadRate();
    }

    private LengthUnit SourceUnit { get; }

    private double FrameRateHz { get; }

    /// <summary>Reads the whole stream.</summary>
    /// <exception cref="TakeFormatException">Anything that is not a well-formed Motive CSV export.</exception>
    public static Take Read(Stream stream, string path) => new MotiveCsvReader(stream, path).ReadData();

    private Take ReadData()
    {
        var expected = ExpectedFrames();
        Take? take = null;
        var count = 0;
        while (_lines.TryReadLine(out var line))
        {
            if (line.IndexOfAnyExcept(_delimiter, (byte)' ', (byte)'\t') < 0)
            {
                continue; // blank line, or only delimiters (spreadsheet padding)
            }
            var frameNumber = ParseRow(line, _lines.LineNumber);
            if (take is null)
            {
                take = Create(frameNumber, FrameCapacity.Initial(_lines.BytesRemaining, _width, expected, line.Length, _layout.Markers.Count));
            }
            else if (count == take.FrameCount)
            {
                var grown = FrameCapacity.Grow(count, take.MarkerCount);
                if (grown < 0)
                {
                    throw new TakeFormatException(_path, MotiveCsvHeader.Location(_lines.LineNumber), "too many frames for one take");
                }
                take = TakeResizer.Resize(take, grown);
            }
            Scatter(take, count);
            count++;
        }
        if (expected is int stated && count < stated)
        {
            throw new TakeFormatException(_path, MotiveCsvHeader.Location(_lines.NextLineNumber),
                string.Create(CultureInfo.InvariantCulture,
                    $"the file ends after {count} data rows but its header says {MotiveCsvLabels.TotalExportedFrames} {stated}: the file is truncated"));
        }
        take ??= Create(0, 0);
        return count == take.FrameCount ? take : TakeResizer.Resize(take, count);
    }

    /// <summary>Parses one data row into <see cref="_row"/> and returns its frame number.</summary>
    private int ParseRow(ReadOnlySpan<byte> line, int lineNumber)
    {
        var cells = new CellCursor(line, _delimiter);
        var row = _row;
        var c = 0;
        var frameNumber = 0;
        while (true)
        {
            if (c >= 2 && c < _width && _parsed[c] && cells.TryNextNumber(_decimalComma, out var number))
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
                    throw new TakeFormatException(_path, MotiveCsvHeader.Location(lineNumber, c),
                        string.Create(CultureInfo.InvariantCulture,
                            $"value '{TextCells.Excerpt(cell)}' beyond the {_width} columns of the header: the columns do not line up"));
                }
            }
            else if (c >= 2)
            {
                if (_parsed[c])
                {
                    row[c] = ParseValue(cell, lineNumber, c);
                }
            }
            else if (c == 0)
            {
                if (!TextCells.TryParseInt(cell, out frameNumber))
                {
                    throw new TakeFormatException(_path, MotiveCsvHeader.Location(lineNumber, c) + " (Frame)",
                        $"'{TextCells.Excerpt(cell)}' is not a frame number");
                }
            }
            else if (!TextCells.IsBlank(cell) && !TextCells.TryParseDouble(TextCells.Trim(cell), _decimalComma, out _))
            {
                throw new TakeFormatException(_path, MotiveCsvHeader.Location(lineNumber, c) + " (Time (Seconds))",
                    $"'{TextCells.Excerpt(cell)}' is not a number");
            }
            c++;
        }
        if (c < _width)
        {
            throw new TakeFormatException(_path, MotiveCsvHeader.Location(lineNumber),
                string.Create(CultureInfo.InvariantCulture,
                    $"the row has {c} columns but the header has {_width}: the columns do not line up (or the file is truncated)"));
        }
        return frameNumber;
    }

    private double ParseValue(ReadOnlySpan<byte> cell, int lineNumber, int column)
    {
        if (cell.IsEmpty)
        {
            return double.NaN;
        }
        if (TextCells.TryParseDouble(cell, _decimalComma, out var value))
        {
            return value;
        }
        var trimmed = TextCells.Trim(cell);
        if (trimmed.IsEmpty)
        {
            return double.NaN;
        }
        if (TextCells.TryParseDouble(trimmed, _decimalComma, out value))
        {
            return value;
        }
        throw new TakeFormatException(_path, $"{MotiveCsvHeader.Location(lineNumber, column)} ({_layout.Describe(column)})",
            $"'{TextCells.Excerpt(cell)}' is not a number");
    }

    private void Scatter(Take take, int frame)
    {
        var row = _row;
        var scale = _unitsPerMetre;
        var markerCount = take.MarkerCount;
        var positions = take.Positions;
        var cols = _markerColumns;
        var baseIndex = frame * markerCount;
        for (var m = 0; m < markerCount; m++)
        {
            var x = row[cols[3 * m]];
            var y = row[cols[3 * m + 1]];
            var z = row[cols[3 * m + 2]];
            if (double.IsFinite(x) && double.IsFinite(y) && double.IsFinite(z))
            {
                positions[baseIndex + m] = new Vec3(x / scale, y / scale, z / scale);
            }
        }
        var bodies = _layout.Bodies;
        for (var b = 0; b < bodies.Count; b++)
        {
            var group = bodies[b];
            var track = take.RigidBodies[b];
            var rx = group[MotiveComponentSlot.RotationX];
            if (rx >= 0)
            {
                var q = new Quat(row[rx], row[group[MotiveComponentSlot.RotationY]], row[group[MotiveComponentSlot.RotationZ]], row[group[MotiveComponentSlot.RotationW]]);
                if (q.IsValid)
                {
                    track.Rotations[frame] = q;
                }
            }
            var position = ReadPosition(group, row, scale);
            if (position.IsValid)
            {
                track.Positions[frame] = position;
            }
            var error = group[MotiveComponentSlot.MeanMarkerError];
            if (error >= 0)
            {
                track.MeanErrorMetres[frame] = (float)(row[error] / scale);
            }
            var attached = group.Attached;
            for (var k = 0; k < attached.Count; k++)
            {
                var marker = track.Markers[k];
                var p = ReadPosition(attached[k], row, scale);
                if (p.IsValid)
                {
                    marker.Positions[frame] = p;
                }
                var quality = attached[k][MotiveComponentSlot.MarkerQuality];
                if (quality >= 0)
                {
                    marker.Quality[frame] = (float)row[quality];
                }
            }
        }
    }

    private static Vec3 ReadPosition(MotiveColumnGroup group, double[] row, double scale)
    {
        var px = group[MotiveComponentSlot.PositionX];
        if (px < 0)
        {
            return Vec3.Missing;
        }
        var x = row[px];
        var y = row[group[MotiveComponentSlot.PositionY]];
        var z = row[group[MotiveComponentSlot.PositionZ]];
        return double.IsFinite(x) && double.IsFinite(y) && double.IsFinite(z) ? new Vec3(x / scale, y / scale, z / scale) : Vec3.Missing;
    }

    private Take Create(int firstFrame, int frames)
    {
        var names = new string[_layout.Markers.Count];
        for (var m = 0; m < names.Length; m++)
        {
            names[m] = _layout.Markers[m].Name;
        }
        Take take;
        try
        {
            take = new Take(FrameRateHz, firstFrame, names, frames)
            {
                SourceUnit = SourceUnit,
                UpAxis = UpAxis.Y,
                SourceFormat = MotiveCsvFile.FormatName,
            };
        }
        catch (OverflowException ex)
        {
            throw new TakeFormatException(_path, string.Empty,
                string.Create(CultureInfo.InvariantCulture, $"too many samples ({frames} frames x {names.Length} markers) for one take"), ex);
        }
        for (var m = 0; m < names.Length; m++)
        {
            take.MarkerIds[m] = _layout.Markers[m].Id;
        }
        take.Metadata.AddRange(_header.Metadata);
        foreach (var group in _layout.Bodies)
        {
            var kind = group.Type == MotiveColumnType.Bone ? RigidBodyKind.Bone : RigidBodyKind.RigidBody;
            var track = new RigidBodyTrack(group.Name, group.Id, kind, frames)
            {
                Parent = group.Parent.Length > 0 ? group.Parent : null,
                HasMeanError = group[MotiveComponentSlot.MeanMarkerError] >= 0,
            };
            foreach (var a in group.Attached)
            {
                track.Markers.Add(new AttachedMarkerTrack(a.Name, a.Id, frames) { HasQuality = a[MotiveComponentSlot.MarkerQuality] >= 0 });
            }
            take.RigidBodies.Add(track);
        }
        return take;
    }

    private int? ExpectedFrames()
    {
        var text = _header.Get(MotiveCsvLabels.TotalExportedFrames);
        return text is not null && int.TryParse(text.Trim(), NumberStyles.Integer, CultureInfo.InvariantCulture, out var n) && n >= 0 ? n : null;
    }

    private double ReadRate()
    {
        foreach (var key in (ReadOnlySpan<string>)[MotiveCsvLabels.ExportFrameRate, MotiveCsvLabels.CaptureFrameRate])
        {
            var text = _header.Get(key);
            if (text is null || text.Trim().Length == 0)
            {
                continue;
            }
            if (!double.TryParse(text.Trim(), NumberStyles.Float, CultureInfo.InvariantCulture, out var rate)
                && !(_decimalComma && double.TryParse(text.Trim().Replace(',', '.'), NumberStyles.Float, CultureInfo.InvariantCulture, out rate)))
            {
                throw new TakeFormatException(_path, MotiveCsvHeader.Location(_header.MetadataLine), $"{key} '{text}' is not a number");
            }
            if (!(rate > 0) || !double.IsFinite(rate))
            {
                throw new TakeFormatException(_path, MotiveCsvHeader.Location(_header.MetadataLine), $"{key} '{text}' is not a positive frame rate");
            }
            return rate;
        }
        throw new TakeFormatException(_path, MotiveCsvHeader.Location(_header.MetadataLine),
            $"no {MotiveCsvLabels.ExportFrameRate} or {MotiveCsvLabels.CaptureFrameRate} in the first row: export the CSV from Motive with header information");
    }

    private LengthUnit ReadUnit()
    {
        var text = _header.Get(MotiveCsvLabels.LengthUnits);
        if (text is null || text.Trim().Length == 0)
        {
            return LengthUnit.Metres; // Motive's native unit; older exports have no Length Units
        }
        if (!LengthUnits.TryParse(text, out var unit))
        {
            throw new TakeFormatException(_path, MotiveCsvHeader.Location(_header.MetadataLine),
                $"unknown {MotiveCsvLabels.LengthUnits} '{text}' (expected Meters, Centimeters or Millimeters)");
        }
        return unit;
    }
}
