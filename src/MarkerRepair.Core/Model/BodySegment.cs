using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Model;

/// <summary>
/// A rigid body segment. Its local frame has its origin at the centroid of its calibrated markers and
/// the take's axes (Motive: Y-up, right-handed) at the segment's reference frame.
/// </summary>
/// <param name="Name">Unique segment name.</param>
/// <param name="Markers">Its markers.</param>
/// <param name="ReferencePose">The segment's pose at its calibration reference frame (metres), or
/// <see cref="RigidTransform.Missing"/>.</param>
public sealed record BodySegment(string Name, IReadOnlyList<SegmentMarker> Markers, RigidTransform ReferencePose);
