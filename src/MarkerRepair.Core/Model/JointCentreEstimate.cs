using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Model;

/// <summary>A joint centre estimated between two segments, in each segment's frame (metres).</summary>
/// <param name="CentreInA">The centre in the first segment's frame.</param>
/// <param name="CentreInB">The centre in the second segment's frame.</param>
/// <param name="RmsResidualMetres">RMS distance between the two segments' placements of the centre over the frames.</param>
/// <param name="Frames">Frames used.</param>
internal readonly record struct JointCentreEstimate(Vec3 CentreInA, Vec3 CentreInB, double RmsResidualMetres, int Frames);
