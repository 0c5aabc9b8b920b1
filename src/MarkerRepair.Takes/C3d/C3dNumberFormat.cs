using System.Buffers.Binary;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Decodes the numbers of one C3D file according to its processor type. Callers pass spans that
/// they have already bounds-checked (at least 2 bytes for 16-bit words, 4 for floats).
/// </summary>
internal readonly record struct C3dNumberFormat(C3dProcessorType Processor)
{
    /// <summary>Intel, the format MarkerRepair writes and keeps parameters in memory.</summary>
    public static C3dNumberFormat Intel => new(C3dProcessorType.Intel);

    /// <summary>A signed 16-bit word.</summary>
    public short ReadInt16(ReadOnlySpan<byte> bytes) => Processor == C3dProcessorType.Mips
        ? BinaryPrimitives.ReadInt16BigEndian(bytes)
        : BinaryPrimitives.ReadInt16LittleEndian(bytes);

    /// <summary>An unsigned 16-bit word.</summary>
    public ushort ReadUInt16(ReadOnlySpan<byte> bytes) => Processor == C3dProcessorType.Mips
        ? BinaryPrimitives.ReadUInt16BigEndian(bytes)
        : BinaryPrimitives.ReadUInt16LittleEndian(bytes);

    /// <summary>A 32-bit float (IEEE little- or big-endian, or VAX F-floating).</summary>
    public float ReadSingle(ReadOnlySpan<byte> bytes) => Processor switch
    {
        C3dProcessorType.Mips => BinaryPrimitives.ReadSingleBigEndian(bytes),
        C3dProcessorType.Dec => DecToSingle(bytes),
        _ => BinaryPrimitives.ReadSingleLittleEndian(bytes),
    };

    /// <summary>
    /// Converts a VAX F-floating number as stored in a DEC C3D file. The first little-endian 16-bit
    /// word holds the sign, the 8-bit exponent (bias 128) and the high mantissa bits; the second word
    /// the low mantissa. With the words swapped the bit layout is IEEE's, and the value is four times
    /// the VAX value (hidden bit 0.1f against 1.f, and bias 128 against 127).
    /// </summary>
    public static float DecToSingle(ReadOnlySpan<byte> bytes)
    {
        var bits = (uint)(bytes[2] | (bytes[3] << 8) | (bytes[0] << 16) | (bytes[1] << 24));
        var exponent = (bits >> 23) & 0xFF;
        if (exponent == 0)
        {
            // VAX zero; with the sign bit set it is the "reserved operand", which has no value.
            return (bits & 0x8000_0000u) != 0 ? float.NaN : 0f;
        }
        if (exponent > 2)
        {
            return BitConverter.UInt32BitsToSingle(bits - (2u << 23));
        }
        return BitConverter.UInt32BitsToSingle(bits) / 4f;
    }

    /// <summary>Rewrites parameter data in place from this file's encoding into Intel encoding.</summary>
    public void ToIntel(Span<byte> data, C3dParameterType type)
    {
        if (Processor == C3dProcessorType.Intel)
        {
            return;
        }
        if (type == C3dParameterType.Int16 && Processor == C3dProcessorType.Mips)
        {
            for (var i = 0; i + 2 <= data.Length; i += 2)
            {
                (data[i], data[i + 1]) = (data[i + 1], data[i]);
            }
        }
        else if (type == C3dParameterType.Single)
        {
            for (var i = 0; i + 4 <= data.Length; i += 4)
            {
                var value = ReadSingle(data.Slice(i, 4));
                BinaryPrimitives.WriteSingleLittleEndian(data.Slice(i, 4), value);
            }
        }
    }
}
