using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Options of a <see cref="HornSolver"/> fit: an optional rotation prior ("two plus a prediction")
/// and the degeneracy threshold.
/// </summary>
/// <param name="PriorRotation">A predicted rotation (last frame's, or the filter's), or <see cref="Quat.Missing"/> for none.</param>
/// <param name="PriorWeight">Weight of the prior relative to the point set's weighted scatter
/// (sum of w |a - mean|^2). Small (1e-3) lets the points decide everything they determine and the prior only the rest.</param>
/// <param name="MinOffAxisSpreadMetres">Below this RMS distance of the template points from their
/// principal axis the set counts as collinear: the twist about the axis is then taken from the prior
/// (or the fit fails without one).</param>
/// <param name="PriorAlways">Use the prior even for a non-degenerate set.</param>
internal readonly record struct HornOptions(Quat PriorRotation, double PriorWeight, double MinOffAxisSpreadMetres, bool PriorAlways)
{
    /// <summary>No prior, 1 mm collinearity threshold.</summary>
    public static readonly HornOptions Default = new(Quat.Missing, 1e-3, 0.001, false);

    /// <summary>A prior rotation with the default weight and threshold.</summary>
    public static HornOptions WithPrior(Quat prior) => Default with { PriorRotation = prior };
}
