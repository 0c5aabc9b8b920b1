namespace MarkerRepair.Core.Pipeline;

/// <summary>How one marker's samples came out of a repair, for the report.</summary>
/// <param name="Marker">The marker's label.</param>
/// <param name="Measured">Measured in the input and output unchanged (or explicitly smoothed).</param>
/// <param name="Filled">Missing in the input and given a value (predicted, rigid body, skeleton, relabelled).</param>
/// <param name="Corrected">Measured in the input but replaced (a rejected jump, a swap exchanged back).</param>
/// <param name="Unavailable">No value in the output (never seen, or past the horizon).</param>
public readonly record struct MarkerRepairCounts(string Marker, int Measured, int Filled, int Corrected, int Unavailable)
{
    /// <summary>All samples counted.</summary>
    public int Total => Measured + Filled + Corrected + Unavailable;
}
