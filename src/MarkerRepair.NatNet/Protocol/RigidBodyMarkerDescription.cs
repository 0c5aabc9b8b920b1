using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>A marker of a rigid-body description (3.0+): offset from the pivot, active label, and (4.0+) name.</summary>
/// <param name="Offset">Offset from the rigid body's pivot, in the body frame, stream units (Motive default: metres).</param>
/// <param name="ActiveLabel">Active-marker label (0 for passive markers).</param>
/// <param name="Name">Marker name (4.0+; empty before).</param>
public readonly record struct RigidBodyMarkerDescription(Vector3 Offset, int ActiveLabel, string Name);
