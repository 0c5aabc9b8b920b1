using System.Buffers.Binary;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Encodes the data section (Intel). Per sample: missing = zero coordinates and residual word -1
/// (the float -1.0 in float storage); estimated by a repair (provenance other than Measured or
/// Relabelled) = residual 0 and camera mask 0; measured = its residual in |scale| steps (at least 1
/// when positive; 1 when unknown) and the source file's camera mask. Analog words come from the
/// source document by frame number (zero where it has none). One frame buffer, reused.
/// </summary>
internal static class C3dDataWriter
{
    public static void Write(Stream stream, Take take, C3dDocument? doc, C3dPointMap map, C3dDataLayout layout, double metresPerUnit)
    {
        var frameSize = checked((int)layout.FrameSize);
        var buffer = new byte[Math.Max(1, frameSize)];
        var markers = take.MarkerCount;
        var positions = take.Positions;
        var residuals = take.Residuals;
        var provenance = take.Provenance;
        var scale = (double)layout.ScaleAbs;
        long written = 0;
        for (var f = 0; f < take.FrameCount; f++)
        {
            var frame = buffer.AsSpan(0, frameSize);
            var docFrame = map.DocFrame(f);
            for (var m = 0; m < markers; m++)
            {
                var i = f * markers + m;
                var p = positions[i];
                var s = frame.Slice(m * layout.PointSize, layout.PointSize);
                if (!p.IsValid)
                {
                    WritePoint(s, layout, 0, 0, 0, -1);
                    continue;
                }
                var word = 0;
                var prov = provenance is null ? SampleProvenance.Measured : provenance[i];
                if (prov is SampleProvenance.Measured or SampleProvenance.Relabelled)
                {
                    var residualByte = ResidualSteps(residuals is null ? float.NaN : residuals[i], metresPerUnit, scale);
                    var docPoint = map.DocPoint(m);
                    var mask = doc is not null && docFrame >= 0 && docPoint >= 0 ? doc.CameraMask(docFrame, docPoint) : (byte)0;
                    word = (mask << 8) | residualByte;
                }
                var x = p.X / metresPerUnit;
                var y = p.Y / metresPerUnit;
                var z = p.Z / metresPerUnit;
                if (layout.IsFloat)
                {
                    WritePoint(s, layout, x, y, z, word);
                }
                else
                {
                    WritePoint(s, layout, x / scale, y / scale, z / scale, word);
                }
            }
            if (layout.AnalogValuesPerFrame > 0)
            {
                var a = frame[(markers * layout.PointSize)..];
                if (doc is not null && docFrame >= 0)
                {
                    WriteAnalog(a, layout, doc.AnalogFrame(docFrame));
                }
                else
                {
                    a.Clear();
                }
            }
            stream.Write(frame);
            written += frameSize;
        }
        var padding = (int)((C3dHeader.Size - written % C3dHeader.Size) % C3dHeader.Size);
        if (padding > 0)
        {
            buffer.AsSpan(0, Math.Min(buffer.Length, padding)).Clear();
            stream.Write(padding <= buffer.Length ? buffer.AsSpan(0, padding) : new byte[padding]);
        }
    }

    /// <summary>A measured residual in |scale| steps, 0..255: unknown = 1; positive never rounds to 0.</summary>
    public static int ResidualSteps(float residualMetres, double metresPerUnit, double scaleAbs)
    {
        if (!(residualMetres >= 0) || float.IsPositiveInfinity(residualMetres))
        {
            return 1;
        }
        var steps = Math.Round(residualMetres / metresPerUnit / scaleAbs);
        if (steps >= 255)
        {
            return 255;
        }
        if (steps < 1)
        {
            return residualMetres > 0 ? 1 : 0;
        }
        return (int)steps;
    }

    /// <summary>Writes X, Y, Z (file units, or integer steps) and the residual/camera word.</summary>
    private static void WritePoint(Span<byte> s, C3dDataLayout layout, double x, double y, double z, int word)
    {
        if (layout.IsFloat)
        {
            BinaryPrimitives.WriteSingleLittleEndian(s, (float)x);
            BinaryPrimitives.WriteSingleLittleEndian(s[4..], (float)y);
            BinaryPrimitives.WriteSingleLittleEndian(s[8..], (float)z);
            BinaryPrimitives.WriteSingleLittleEndian(s[12..], word);
        }
        else
        {
            BinaryPrimitives.WriteInt16LittleEndian(s, ToInt16(x));
            BinaryPrimitives.WriteInt16LittleEndian(s[2..], ToInt16(y));
            BinaryPrimitives.WriteInt16LittleEndian(s[4..], ToInt16(z));
            BinaryPrimitives.WriteInt16LittleEndian(s[6..], (short)word);
        }
    }

    private static void WriteAnalog(Span<byte> target, C3dDataLayout layout, ReadOnlySpan<float> values)
    {
        for (var k = 0; k < values.Length; k++)
        {
            if (layout.IsFloat)
            {
                BinaryPrimitives.WriteSingleLittleEndian(target[(4 * k)..], values[k]);
            }
            else if (layout.AnalogUnsigned)
            {
                var v = float.IsFinite(values[k]) ? Math.Clamp(Math.Round(values[k]), 0, ushort.MaxValue) : 0;
                BinaryPrimitives.WriteUInt16LittleEndian(target[(2 * k)..], (ushort)v);
            }
            else
            {
                BinaryPrimitives.WriteInt16LittleEndian(target[(2 * k)..], ToInt16(values[k]));
            }
        }
    }

    private static short ToInt16(double value) =>
        double.IsFinite(value) ? (short)Math.Clamp(Math.Round(value), -short.MaxValue, short.MaxValue) : (short)0;
}
