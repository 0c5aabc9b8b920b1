using System.Buffers.Binary;
using System.Text;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>
/// Builds a minimal C3D file by hand, in memory, for any processor type (84 Intel, 85 DEC, 86 MIPS),
/// independently of the production writer: header in block 1, a POINT (and optional ANALOG) group in
/// block 2, data from block 3. Point values are (x, y, z, residual word) per point per frame in file
/// units (integer steps for integer storage).
/// </summary>
internal sealed class SyntheticC3d
{
    public byte Processor { get; init; } = 84;

    public bool FloatStorage { get; init; } = true;

    public float Scale { get; init; } = -0.1f;

    public float Rate { get; init; } = 100f;

    public int FirstFrameField { get; init; } = 1;

    public string Units { get; init; } = "mm";

    public string[] Labels { get; init; } = ["A", "B"];

    /// <summary>[frame][point * 4 + k]: x, y, z, residual word.</summary>
    public float[][] Points { get; init; } = [];

    /// <summary>Analog channels (0 = none) and samples per frame; values [frame][sample * channels + channel].</summary>
    public int AnalogChannels { get; init; }

    public int AnalogSamplesPerFrame { get; init; } = 1;

    public float[][] Analog { get; init; } = [];

    /// <summary>ANALOG:FORMAT text (e.g. UNSIGNED), or null for none.</summary>
    public string? AnalogFormat { get; init; }

    /// <summary>VAX F-floating bytes of a (normal or zero) float: four times the IEEE value with its two
    /// 16-bit words swapped. 1.0 is 80 40 00 00. NaN becomes the reserved operand (sign set, exponent 0).</summary>
    public static void WriteVax(Span<byte> target, float value)
    {
        if (float.IsNaN(value))
        {
            target[..4].Clear();
            target[1] = 0x80;
            return;
        }
        if (value == 0)
        {
            target[..4].Clear();
            return;
        }
        var bits = BitConverter.SingleToUInt32Bits(value) + (2u << 23);
        target[0] = (byte)(bits >> 16);
        target[1] = (byte)(bits >> 24);
        target[2] = (byte)bits;
        target[3] = (byte)(bits >> 8);
    }

    public byte[] Build()
    {
        var frames = Points.Length;
        var points = Labels.Length;
        var analogPerFrame = AnalogChannels * AnalogSamplesPerFrame;
        var word = FloatStorage ? 4 : 2;
        var frameBytes = (points * 4 + analogPerFrame) * word;
        var dataBlocks = (frames * frameBytes + 511) / 512;
        var file = new byte[512 * (2 + dataBlocks)];

        // Header.
        file[0] = 2;
        file[1] = 0x50;
        Int16(file.AsSpan(2), points);
        Int16(file.AsSpan(4), analogPerFrame);
        Int16(file.AsSpan(6), FirstFrameField);
        Int16(file.AsSpan(8), FirstFrameField + frames - 1);
        Float(file.AsSpan(12), Scale);
        Int16(file.AsSpan(16), 3);
        Int16(file.AsSpan(18), AnalogSamplesPerFrame);
        Float(file.AsSpan(20), Rate);

        // Parameters.
        var p = new List<byte>();
        p.AddRange([1, 0x50, 1, Processor]);
        Group(p, 1, "POINT");
        Scalar16(p, 1, "USED", points);
        ScalarFloat(p, 1, "SCALE", Scale);
        ScalarFloat(p, 1, "RATE", Rate);
        Scalar16(p, 1, "FRAMES", frames);
        Scalar16(p, 1, "DATA_START", 3);
        Chars(p, 1, "UNITS", [Units]);
        Chars(p, 1, "LABELS", Labels);
        if (AnalogChannels > 0)
        {
            Group(p, 2, "ANALOG");
            Scalar16(p, 2, "USED", AnalogChannels);
            ScalarFloat(p, 2, "RATE", Rate * AnalogSamplesPerFrame);
            if (AnalogFormat is not null)
            {
                Chars(p, 2, "FORMAT", [AnalogFormat]);
            }
        }
        if (p.Count > 510)
        {
            throw new InvalidOperationException("synthetic parameters do not fit one block");
        }
        p.CopyTo(file, 512);

        // Data.
        var at = 1024;
        for (var f = 0; f < frames; f++)
        {
            foreach (var v in Points[f])
            {
                Value(file.AsSpan(at), v);
                at += word;
            }
            for (var k = 0; k < analogPerFrame; k++)
            {
                Value(file.AsSpan(at), Analog[f][k]);
                at += word;
            }
        }
        return file;
    }

    private void Value(Span<byte> target, float v)
    {
        if (FloatStorage)
        {
            Float(target, v);
        }
        else
        {
            Int16(target, (int)v);
        }
    }

    private void Int16(Span<byte> target, int value)
    {
        if (Processor == 86)
        {
            BinaryPrimitives.WriteInt16BigEndian(target, unchecked((short)value));
        }
        else
        {
            BinaryPrimitives.WriteInt16LittleEndian(target, unchecked((short)value));
        }
    }

    private void Float(Span<byte> target, float value)
    {
        switch (Processor)
        {
            case 85:
                WriteVax(target, value);
                break;
            case 86:
                BinaryPrimitives.WriteSingleBigEndian(target, value);
                break;
            default:
                BinaryPrimitives.WriteSingleLittleEndian(target, value);
                break;
        }
    }

    private void Group(List<byte> p, int id, string name)
    {
        p.Add((byte)name.Length);
        p.Add((byte)(sbyte)-id);
        p.AddRange(Encoding.ASCII.GetBytes(name));
        p.AddRange(Word(3));
        p.Add(0);
    }

    private void Scalar16(List<byte> p, int group, string name, int value)
    {
        var data = new byte[2];
        Int16(data, value);
        Parameter(p, group, name, 2, [], data);
    }

    private void ScalarFloat(List<byte> p, int group, string name, float value)
    {
        var data = new byte[4];
        Float(data, value);
        Parameter(p, group, name, 4, [], data);
    }

    private void Chars(List<byte> p, int group, string name, string[] values)
    {
        var length = values.Max(v => v.Length);
        var data = new byte[length * values.Length];
        data.AsSpan().Fill((byte)' ');
        for (var i = 0; i < values.Length; i++)
        {
            Encoding.ASCII.GetBytes(values[i]).CopyTo(data, i * length);
        }
        Parameter(p, group, name, unchecked((byte)-1), values.Length == 1 ? [(byte)length] : [(byte)length, (byte)values.Length], data);
    }

    private void Parameter(List<byte> p, int group, string name, byte type, byte[] dims, byte[] data)
    {
        p.Add((byte)name.Length);
        p.Add((byte)group);
        p.AddRange(Encoding.ASCII.GetBytes(name));
        p.AddRange(Word(2 + 2 + dims.Length + data.Length + 1));
        p.Add(type);
        p.Add((byte)dims.Length);
        p.AddRange(dims);
        p.AddRange(data);
        p.Add(0);
    }

    private byte[] Word(int value)
    {
        var b = new byte[2];
        Int16(b, value);
        return b;
    }
}
