namespace MarkerRepair.Takes.C3d;

/// <summary>The processor type byte of a C3D parameter section (byte 4): how numbers are encoded.</summary>
internal enum C3dProcessorType : byte
{
    /// <summary>Intel: little-endian integers, IEEE 754 little-endian floats.</summary>
    Intel = 84,

    /// <summary>DEC (VAX): little-endian integers, VAX F-floating floats (word-swapped, exponent bias 128).</summary>
    Dec = 85,

    /// <summary>MIPS / SGI: big-endian integers and IEEE 754 big-endian floats.</summary>
    Mips = 86,
}
