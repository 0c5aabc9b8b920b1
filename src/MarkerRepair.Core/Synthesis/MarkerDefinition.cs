using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>One marker of the synthetic figure: its label without prefix, its segment and its
/// position in the segment's frame, metres (X forward, Y up, Z right at rest).</summary>
internal readonly record struct MarkerDefinition(string Name, int Segment, Vec3 OffsetMetres);
