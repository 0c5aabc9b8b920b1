using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>Options for <see cref="MotiveCsvFile.Write"/>.</summary>
public sealed record MotiveCsvWriteOptions
{
    /// <summary>The length unit of the written positions and mean marker errors ("Length Units"
    /// in the first row). Null: the take's <see cref="Take.SourceUnit"/>.</summary>
    public LengthUnit? Units { get; init; }
}
