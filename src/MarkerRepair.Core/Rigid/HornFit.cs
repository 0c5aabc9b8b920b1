namespace MarkerRepair.Core.Rigid;

/// <summary>The result of a <see cref="HornSolver"/> fit.</summary>
/// <param name="Pose">Maps template (segment-frame) points onto the measured points; metres.</param>
/// <param name="RmsResidualMetres">Weighted RMS distance between the mapped template and the measured points.</param>
/// <param name="PointCount">How many point pairs took part (finite, positive weight).</param>
/// <param name="UsedPrior">True when the rotation prior entered the fit (a degenerate set, or asked always).</param>
internal readonly record struct HornFit(RigidTransform Pose, double RmsResidualMetres, int PointCount, bool UsedPrior);
