using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Decodes the data section into preallocated arrays. Per point: coordinates (floats, or integers
/// times |scale|) and the residual/camera word (for float storage the 4th float, converted to an
/// integer): negative = invalid; low byte x |scale| = residual; bits 8..14 = camera mask. A point
/// is missing when its word is negative, a coordinate is not finite, or all three are exactly 0.
/// The caller has checked that <c>frames x FrameSize</c> bytes exist from <c>dataOffset</c>.
/// Allocates nothing per frame.
/// </summary>
internal static class C3dDataReader
{
    public static void Read(
        ReadOnlySpan<byte> data,
        C3dDataLayout layout,
        C3dNumberFormat format,
        int frames,
        double metresPerUnit,
        Vec3[] positions,
        float[] residualsMetres,
        byte[] cameraMasks,
        float[] analog)
    {
        var frameSize = (int)layout.FrameSize;
        var points = layout.PointCount;
        var analogCount = layout.AnalogValuesPerFrame;
        var scale = (double)layout.ScaleAbs;
        for (var f = 0; f < frames; f++)
        {
            var frame = data.Slice(f * frameSize, frameSize);
            for (var p = 0; p < points; p++)
            {
                var i = f * points + p;
                double x, y, z;
                int word;
                if (layout.IsFloat)
                {
                    var s = frame.Slice(p * 16, 16);
                    x = format.ReadSingle(s);
                    y = format.ReadSingle(s[4..]);
                    z = format.ReadSingle(s[8..]);
                    word = FloatWord(format.ReadSingle(s[12..]));
                }
                else
                {
                    var s = frame.Slice(p * 8, 8);
                    x = format.ReadInt16(s) * scale;
                    y = format.ReadInt16(s[2..]) * scale;
                    z = format.ReadInt16(s[4..]) * scale;
                    word = format.ReadInt16(s[6..]);
                }
                var missing = word < 0
                    || !double.IsFinite(x) || !double.IsFinite(y) || !double.IsFinite(z)
                    || (x == 0 && y == 0 && z == 0);
                cameraMasks[i] = word < 0 ? (byte)0 : (byte)((word >> 8) & 0x7F);
                if (missing)
                {
                    positions[i] = Vec3.Missing;
                    residualsMetres[i] = float.NaN;
                }
                else
                {
                    positions[i] = new Vec3(x * metresPerUnit, y * metresPerUnit, z * metresPerUnit);
                    residualsMetres[i] = (float)((word & 0xFF) * scale * metresPerUnit);
                }
            }
            if (analogCount > 0)
            {
                var a = frame[(points * layout.PointSize)..];
                var target = analog.AsSpan(f * analogCount, analogCount);
                for (var k = 0; k < analogCount; k++)
                {
                    target[k] = layout.IsFloat
                        ? format.ReadSingle(a.Slice(4 * k, 4))
                        : layout.AnalogUnsigned ? format.ReadUInt16(a.Slice(2 * k, 2)) : format.ReadInt16(a.Slice(2 * k, 2));
                }
            }
        }
    }

    /// <summary>The residual/camera word of float storage: the float's integer part; negative or NaN = invalid (-1).</summary>
    private static int FloatWord(float value)
    {
        if (!(value >= 0))
        {
            return -1;
        }
        return value >= int.MaxValue ? int.MaxValue : (int)value;
    }
}
