using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Model;

/// <summary>A marker of a body segment: its place in the segment's frame and how much it moves about it.</summary>
/// <param name="Name">The marker's label, as in the take.</param>
/// <param name="LocalPositionMetres">Position in the segment's local frame, metres; <see cref="Vec3.Missing"/>
/// when not calibrated (a marker moved to another segment by hand): the per-frame solver then learns it.</param>
/// <param name="SpreadMetres">RMS distance between the marker and its template prediction during calibration,
/// metres (skin motion and noise); NaN when unknown.</param>
public sealed record SegmentMarker(string Name, Vec3 LocalPositionMetres, double SpreadMetres);
