using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>How <see cref="C3dFile.Write"/> encodes a take.</summary>
public sealed record C3dWriteOptions
{
    /// <summary>The length unit of the file (POINT:UNITS): millimetres, metres or centimetres.
    /// Null (the default) keeps the take's <see cref="Take.SourceUnit"/>.</summary>
    public LengthUnit? Units { get; init; }

    /// <summary>Store points as 16-bit integers times POINT:SCALE instead of 32-bit floats (the default).
    /// Integer storage quantises each coordinate to the scale, chosen to cover the largest coordinate
    /// (or kept from an integer source file when it still does).</summary>
    public bool IntegerStorage { get; init; }
}
