using System.Globalization;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.Trc;

/// <summary>
/// Writes a take as a tab-separated TRC file (PathFileType 4, (X/Y/Z)) with the standard header.
/// Lengths have nanometre resolution (6 decimals in mm, as Motive writes; 7 in cm; 9 in m); a missing sample is three blank cells, never NaN (OpenSim rejects NaN).
/// </summary>
internal static class TrcWriter
{
    private const byte Tab = (byte)'\t';
    private const byte NewLine = (byte)'\n';

    /// <summary>Writes the take.</summary>
    public static void Write(Take take, Stream stream, TrcWriteOptions? options)
    {
        ArgumentNullException.ThrowIfNull(take);
        ArgumentNullException.ThrowIfNull(stream);
        var unit = options?.Units ?? take.SourceUnit;
        var scale = UnitScale.UnitsPerMetre(unit);
        foreach (var name in take.MarkerNames)
        {
            if (name.AsSpan().IndexOfAny("\t\r\n") >= 0)
            {
                throw new ArgumentException($"marker name '{name}' contains a tab or line break, which a TRC file cannot hold", nameof(take));
            }
        }

        var w = new Utf8TextWriter(stream);
        var rate = take.FrameRateHz.ToString(CultureInfo.InvariantCulture);
        var frames = take.FrameCount.ToString(CultureInfo.InvariantCulture);

        Line(w, TrcLabels.PathFileType, TrcLabels.PathFileTypeValue, TrcLabels.PathFileTypeFormat, Clean(Original(take, TrcLabels.FileName) ?? string.Empty));
        Line(w, TrcLabels.DataRate, TrcLabels.CameraRate, TrcLabels.NumFrames, TrcLabels.NumMarkers, TrcLabels.Units,
            TrcLabels.OrigDataRate, TrcLabels.OrigDataStartFrame, TrcLabels.OrigNumFrames);
        Line(w, rate,
            Clean(Original(take, TrcLabels.CameraRate) ?? rate),
            frames,
            take.MarkerCount.ToString(CultureInfo.InvariantCulture),
            LengthUnits.Symbol(unit),
            Clean(Original(take, TrcLabels.OrigDataRate) ?? rate),
            Clean(Original(take, TrcLabels.OrigDataStartFrame) ?? take.FirstFrame.ToString(CultureInfo.InvariantCulture)),
            Clean(Original(take, TrcLabels.OrigNumFrames) ?? frames));

        w.WriteText(TrcLabels.FrameColumn);
        w.WriteByte(Tab);
        w.WriteText(TrcLabels.TimeColumn);
        foreach (var name in take.MarkerNames)
        {
            w.WriteByte(Tab);
            w.WriteText(name);
            w.WriteByte(Tab);
            w.WriteByte(Tab);
        }
        w.WriteByte(NewLine);
        w.WriteByte(Tab);
        for (var m = 1; m <= take.MarkerCount; m++)
        {
            foreach (var axis in "XYZ")
            {
                w.WriteByte(Tab);
                w.WriteByte((byte)axis);
                w.WriteInt(m);
            }
        }
        w.WriteByte(NewLine);
        w.WriteByte(NewLine);

        var positions = take.Positions;
        var markers = take.MarkerCount;
        for (var f = 0; f < take.FrameCount; f++)
        {
            w.WriteInt(take.FrameNumber(f));
            w.WriteByte(Tab);
            w.WriteFixed6(f / take.FrameRateHz);
            var row = f * markers;
            for (var m = 0; m < markers; m++)
            {
                var p = positions[row + m];
                if (p.IsValid)
                {
                    w.WriteByte(Tab);
                    w.WriteLength(p.X * scale, UnitScale.LengthDecimals(scale));
                    w.WriteByte(Tab);
                    w.WriteLength(p.Y * scale, UnitScale.LengthDecimals(scale));
                    w.WriteByte(Tab);
                    w.WriteLength(p.Z * scale, UnitScale.LengthDecimals(scale));
                }
                else
                {
                    w.WriteByte(Tab);
                    w.WriteByte(Tab);
                    w.WriteByte(Tab);
                }
            }
            w.WriteByte(NewLine);
        }
        w.Flush();
    }

    private static void Line(Utf8TextWriter w, params ReadOnlySpan<string> cells)
    {
        for (var i = 0; i < cells.Length; i++)
        {
            if (i > 0)
            {
                w.WriteByte(Tab);
            }
            w.WriteText(cells[i]);
        }
        w.WriteByte(NewLine);
    }

    /// <summary>The take's own value for a TRC header key (from a TRC it was read from), or null.</summary>
    private static string? Original(Take take, string key)
    {
        foreach (var pair in take.Metadata)
        {
            if (pair.Key.Equals(key, StringComparison.OrdinalIgnoreCase) && pair.Value.Trim().Length > 0)
            {
                return pair.Value.Trim();
            }
        }
        return null;
    }

    private static string Clean(string text) => text.Replace('\t', ' ').Replace('\r', ' ').Replace('\n', ' ');
}
