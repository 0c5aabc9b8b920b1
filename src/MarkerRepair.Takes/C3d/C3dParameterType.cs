namespace MarkerRepair.Takes.C3d;

/// <summary>The type byte of a C3D parameter; its absolute value is the element size in bytes.</summary>
internal enum C3dParameterType : sbyte
{
    /// <summary>Characters (strings are arrays whose first dimension is the string length).</summary>
    Char = -1,

    /// <summary>Bytes.</summary>
    Byte = 1,

    /// <summary>16-bit integers.</summary>
    Int16 = 2,

    /// <summary>32-bit floats.</summary>
    Single = 4,
}
