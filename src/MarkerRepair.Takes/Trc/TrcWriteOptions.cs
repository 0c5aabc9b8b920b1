using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Trc;

/// <summary>Options for <see cref="TrcFile.Write"/>.</summary>
public sealed record TrcWriteOptions
{
    /// <summary>The length unit of the written coordinates (the header's Units: mm, cm or m).
    /// Null: the take's <see cref="Take.SourceUnit"/>.</summary>
    public LengthUnit? Units { get; init; }
}
