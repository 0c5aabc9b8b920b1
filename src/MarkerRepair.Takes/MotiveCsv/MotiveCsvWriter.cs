using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// Writes a take in Motive's own CSV layout (Format Version 1.23): the key/value first row, a blank
/// line, the Type / Name / ID (/ Parent) rows, the component row, the axis row, then one row per
/// frame. Columns follow Motive's order: each rigid body or bone (Rotation X,Y,Z,W, Position X,Y,Z,
/// Mean Marker Error when present) followed by its attached markers (Position X,Y,Z, Marker Quality
/// when present), then the markers (Position X,Y,Z). Lengths have nanometre resolution (6 decimals in mm, as Motive writes; 7 in cm; 9 in m), missing ones are
/// empty cells, lines end with LF.
/// </summary>
internal static class MotiveCsvWriter
{
    private const byte Comma = (byte)',';
    private const byte NewLine = (byte)'\n';

    /// <summary>Writes the take.</summary>
    public static void Write(Take take, Stream stream, MotiveCsvWriteOptions? options) => Write(take, stream, options, parallel: true);

    /// <summary>As <see cref="Write(Take, Stream, MotiveCsvWriteOptions?)"/>; <paramref name="parallel"/> false formats
    /// every row on the calling thread (the bytes are the same).</summary>
    internal static void Write(Take take, Stream stream, MotiveCsvWriteOptions? options, bool parallel)
    {
        ArgumentNullException.ThrowIfNull(take);
        ArgumentNullException.ThrowIfNull(stream);
        var unit = options?.Units ?? take.SourceUnit;
        var scale = UnitScale.UnitsPerMetre(unit);
        Validate(take);

        var w = new Utf8TextWriter(stream);
        WriteFirstRow(w, take, unit);
        w.WriteByte(NewLine);
        WriteHeaderRows(w, take);
        WriteData(w, take, scale, parallel);
        w.Flush();
    }

    private static void Validate(Take take)
    {
        foreach (var body in take.RigidBodies)
        {
            if (body.Positions.Length < take.FrameCount || body.Rotations.Length < take.FrameCount || body.MeanErrorMetres.Length < take.FrameCount)
            {
                throw new ArgumentException($"rigid body '{body.Name}' has fewer samples than the take's {take.FrameCount} frames", nameof(take));
            }
            foreach (var marker in body.Markers)
            {
                if (marker.Positions.Length < take.FrameCount || marker.Quality.Length < take.FrameCount)
                {
                    throw new ArgumentException($"marker '{marker.Name}' of '{body.Name}' has fewer samples than the take's {take.FrameCount} frames", nameof(take));
                }
            }
        }
    }

    private static void WriteFirstRow(Utf8TextWriter w, Take take, LengthUnit unit)
    {
        var rate = take.FrameRateHz.ToString("F6", CultureInfo.InvariantCulture);
        var count = take.FrameCount.ToString(CultureInfo.InvariantCulture);
        var first = true;
        void Pair(Utf8TextWriter writer, string key, string value)
        {
            if (!first)
            {
                writer.WriteByte(Comma);
            }
            first = false;
            WriteCell(writer, key);
            writer.WriteByte(Comma);
            WriteCell(writer, value);
        }
        Pair(w, MotiveCsvLabels.FormatVersion, MotiveCsvLabels.FormatVersionValue);
        Pair(w, MotiveCsvLabels.TakeName, Original(take, MotiveCsvLabels.TakeName) ?? string.Empty);
        Pair(w, MotiveCsvLabels.TakeNotes, Original(take, MotiveCsvLabels.TakeNotes) ?? string.Empty);
        Pair(w, MotiveCsvLabels.CaptureFrameRate, Original(take, MotiveCsvLabels.CaptureFrameRate) ?? rate);
        Pair(w, MotiveCsvLabels.ExportFrameRate, rate);
        Pair(w, MotiveCsvLabels.CaptureStartTime, Original(take, MotiveCsvLabels.CaptureStartTime) ?? string.Empty);
        Pair(w, MotiveCsvLabels.CaptureStartFrame, Original(take, MotiveCsvLabels.CaptureStartFrame) ?? take.FirstFrame.ToString(CultureInfo.InvariantCulture));
        Pair(w, MotiveCsvLabels.TotalFramesInTake, Original(take, MotiveCsvLabels.TotalFramesInTake) ?? count);
        Pair(w, MotiveCsvLabels.TotalExportedFrames, count);
        Pair(w, MotiveCsvLabels.RotationType, MotiveCsvLabels.Quaternion);
        Pair(w, MotiveCsvLabels.LengthUnits, LengthUnits.MotiveName(unit));
        Pair(w, MotiveCsvLabels.CoordinateSpace, Original(take, MotiveCsvLabels.CoordinateSpace) ?? MotiveCsvLabels.Global);
        w.WriteByte(NewLine);
    }

    /// <summary>The take's own value for a Motive first-row key (from a Motive CSV it was read from), or null.</summary>
    private static string? Original(Take take, string key)
    {
        foreach (var pair in take.Metadata)
        {
            if (pair.Key.Trim().Equals(key, StringComparison.OrdinalIgnoreCase) && pair.Value.Trim().Length > 0)
            {
                return pair.Value;
            }
        }
        return null;
    }

    private static void WriteHeaderRows(Utf8TextWriter w, Take take)
    {
        var columns = Columns(take);
        var anyParent = false;
        foreach (var body in take.RigidBodies)
        {
            anyParent |= !string.IsNullOrEmpty(body.Parent);
        }
        WriteHeaderRow(w, MotiveCsvLabels.TypeRow, columns, static c => c.Type, quote: false);
        WriteHeaderRow(w, MotiveCsvLabels.NameRow, columns, static c => c.Name, quote: false);
        WriteHeaderRow(w, MotiveCsvLabels.IdRow, columns, static c => c.Id, quote: true);
        if (anyParent)
        {
            WriteHeaderRow(w, MotiveCsvLabels.ParentRow, columns, static c => c.Parent, quote: false);
        }
        WriteHeaderRow(w, string.Empty, columns, static c => c.Component, quote: false);
        WriteCell(w, MotiveCsvLabels.Frame);
        w.WriteByte(Comma);
        WriteCell(w, MotiveCsvLabels.TimeSeconds);
        foreach (var c in columns)
        {
            w.WriteByte(Comma);
            WriteCell(w, c.Axis);
        }
        w.WriteByte(NewLine);
    }

    private static void WriteHeaderRow(Utf8TextWriter w, string label, List<MotiveCsvWriterColumn> columns, Func<MotiveCsvWriterColumn, string> cell, bool quote)
    {
        w.WriteByte(Comma);
        WriteCell(w, label);
        foreach (var c in columns)
        {
            w.WriteByte(Comma);
            var text = cell(c);
            if (quote && text.Length > 0)
            {
                WriteQuoted(w, text);
            }
            else
            {
                WriteCell(w, text);
            }
        }
        w.WriteByte(NewLine);
    }

    private static List<MotiveCsvWriterColumn> Columns(Take take)
    {
        var columns = new List<MotiveCsvWriterColumn>();
        foreach (var body in take.RigidBodies)
        {
            var type = body.Kind == RigidBodyKind.Bone ? MotiveCsvLabels.Bone : MotiveCsvLabels.RigidBody;
            var parent = body.Parent ?? string.Empty;
            foreach (var axis in (ReadOnlySpan<string>)["X", "Y", "Z", "W"])
            {
                columns.Add(new MotiveCsvWriterColumn(type, body.Name, body.Id, parent, MotiveCsvLabels.Rotation, axis));
            }
            AddPosition(columns, type, body.Name, body.Id, parent);
            if (body.HasMeanError)
            {
                columns.Add(new MotiveCsvWriterColumn(type, body.Name, body.Id, parent, MotiveCsvLabels.MeanMarkerError, string.Empty));
            }
            var markerType = body.Kind == RigidBodyKind.Bone ? MotiveCsvLabels.BoneMarker : MotiveCsvLabels.RigidBodyMarker;
            foreach (var marker in body.Markers)
            {
                // The Parent row names the owning body, so the markers find it again on reading.
                AddPosition(columns, markerType, marker.Name, marker.Id, body.Name);
                if (marker.HasQuality)
                {
                    columns.Add(new MotiveCsvWriterColumn(markerType, marker.Name, marker.Id, body.Name, MotiveCsvLabels.MarkerQuality, string.Empty));
                }
            }
        }
        for (var m = 0; m < take.MarkerCount; m++)
        {
            AddPosition(columns, MotiveCsvLabels.Marker, take.MarkerNames[m], take.MarkerIds[m], string.Empty);
        }
        return columns;
    }

    private static void AddPosition(List<MotiveCsvWriterColumn> columns, string type, string name, string id, string parent)
    {
        columns.Add(new MotiveCsvWriterColumn(type, name, id, parent, MotiveCsvLabels.Position, "X"));
        columns.Add(new MotiveCsvWriterColumn(type, name, id, parent, MotiveCsvLabels.Position, "Y"));
        columns.Add(new MotiveCsvWriterColumn(type, name, id, parent, MotiveCsvLabels.Position, "Z"));
    }

    /// <summary>Rows formatted per chunk on the thread pool; chunks are written in order, so the bytes are those of
    /// a row-by-row write. The stream is written on another thread while the next chunks are formatted (two sets of
    /// buffers take turns): on <c>markerrepair bench replay</c>'s one-hour take the write went from 5.9-6.0 s to 4.9 s.</summary>
    internal const int RowsPerChunk = 4096;

    private static void WriteData(Utf8TextWriter w, Take take, double scale, bool parallel)
    {
        var frames = take.FrameCount;
        if (!parallel || frames <= RowsPerChunk || Environment.ProcessorCount < 2)
        {
            WriteRows(w, take, scale, 0, frames);
            return;
        }
        w.Flush();
        var chunks = (frames + RowsPerChunk - 1) / RowsPerChunk;
        var inFlight = Math.Max(2, Environment.ProcessorCount);
        MemoryStream[][] sets = [new MemoryStream[inFlight], new MemoryStream[inFlight]];
        Task? writing = null;
        try
        {
            for (var first = 0; first < chunks; first += inFlight)
            {
                var count = Math.Min(inFlight, chunks - first);
                // The set written two batches ago: its write was awaited before the last one started.
                var buffers = sets[(first / inFlight) & 1];
                try
                {
                    Parallel.For(0, count, k =>
                    {
                        var buffer = buffers[k] ??= new MemoryStream();
                        buffer.SetLength(0);
                        var chunkWriter = new Utf8TextWriter(buffer);
                        var start = (first + k) * RowsPerChunk;
                        WriteRows(chunkWriter, take, scale, start, Math.Min(frames, start + RowsPerChunk));
                        chunkWriter.Flush();
                    });
                }
                catch (AggregateException e) when (e.InnerExceptions.Count == 1)
                {
                    // The formatting's own error, as a row-by-row write would have thrown it.
                    System.Runtime.ExceptionServices.ExceptionDispatchInfo.Capture(e.InnerExceptions[0]).Throw();
                }
                writing?.GetAwaiter().GetResult();
                writing = null;
                writing = Task.Run(() => WriteBuffers(w, buffers, count));
            }
            writing?.GetAwaiter().GetResult();
            writing = null;
        }
        finally
        {
            // Formatting failed: let the write in flight end before the caller closes the stream (its own error,
            // if any, is secondary to the one already on its way).
            if (writing is not null)
            {
                try
                {
                    writing.Wait();
                }
                catch (AggregateException)
                {
                }
            }
        }
    }

    private static void WriteBuffers(Utf8TextWriter w, MemoryStream[] buffers, int count)
    {
        for (var k = 0; k < count; k++)
        {
            w.WriteBytes(buffers[k].GetBuffer().AsSpan(0, (int)buffers[k].Length));
        }
    }

    private static void WriteRows(Utf8TextWriter w, Take take, double scale, int from, int to)
    {
        var markerCount = take.MarkerCount;
        var positions = take.Positions;
        var bodies = take.RigidBodies;
        for (var f = from; f < to; f++)
        {
            w.WriteInt(take.FrameNumber(f));
            w.WriteByte(Comma);
            w.WriteFixed6(f / take.FrameRateHz);
            for (var b = 0; b < bodies.Count; b++)
            {
                var body = bodies[b];
                var q = body.Rotations[f];
                if (q.IsValid)
                {
                    Value(w, q.X, 1);
                    Value(w, q.Y, 1);
                    Value(w, q.Z, 1);
                    Value(w, q.W, 1);
                }
                else
                {
                    Empty(w, 4);
                }
                Position(w, body.Positions[f], scale);
                if (body.HasMeanError)
                {
                    Value(w, body.MeanErrorMetres[f], scale);
                }
                var markers = body.Markers;
                for (var k = 0; k < markers.Count; k++)
                {
                    Position(w, markers[k].Positions[f], scale);
                    if (markers[k].HasQuality)
                    {
                        Value(w, markers[k].Quality[f], 1);
                    }
                }
            }
            var row = f * markerCount;
            for (var m = 0; m < markerCount; m++)
            {
                Position(w, positions[row + m], scale);
            }
            w.WriteByte(NewLine);
        }
    }

    private static void Position(Utf8TextWriter w, Vec3 p, double scale)
    {
        if (p.IsValid)
        {
            w.WriteByte(Comma);
            w.WriteLength(p.X * scale, UnitScale.LengthDecimals(scale));
            w.WriteByte(Comma);
            w.WriteLength(p.Y * scale, UnitScale.LengthDecimals(scale));
            w.WriteByte(Comma);
            w.WriteLength(p.Z * scale, UnitScale.LengthDecimals(scale));
        }
        else
        {
            Empty(w, 3);
        }
    }

    private static void Value(Utf8TextWriter w, double value, double scale)
    {
        w.WriteByte(Comma);
        if (double.IsFinite(value))
        {
            w.WriteFixed6(value * scale);
        }
    }

    private static void Empty(Utf8TextWriter w, int cells)
    {
        for (var i = 0; i < cells; i++)
        {
            w.WriteByte(Comma);
        }
    }

    /// <summary>Writes a header cell, quoting it only when it holds a comma, quote or line break.</summary>
    private static void WriteCell(Utf8TextWriter w, string text)
    {
        if (text.AsSpan().IndexOfAny(",\"\r\n") >= 0)
        {
            WriteQuoted(w, text);
        }
        else
        {
            w.WriteText(text);
        }
    }

    private static void WriteQuoted(Utf8TextWriter w, string text)
    {
        w.WriteByte((byte)'"');
        w.WriteText(text.Replace("\"", "\"\"", StringComparison.Ordinal));
        w.WriteByte((byte)'"');
    }
}
