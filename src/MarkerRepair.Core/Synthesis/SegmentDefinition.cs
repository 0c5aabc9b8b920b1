using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>One rigid segment of the synthetic figure: its name, its parent (-1 for the root) and
/// the position of its origin (the joint with the parent) in the parent's frame, metres.</summary>
internal readonly record struct SegmentDefinition(string Name, int Parent, Vec3 JointOffsetMetres);
