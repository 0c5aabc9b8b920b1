using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>A marker carried inside a rigid body in NatNet 2.x frames (dropped from the frame in 3.0+).</summary>
/// <param name="Position">Position in the stream's units (Motive default: metres), Motive axes (Y-up, right-handed).</param>
/// <param name="Id">The marker id.</param>
/// <param name="Size">The marker diameter, same units as <paramref name="Position"/>.</param>
public readonly record struct RigidBodyMarker(Vector3 Position, int Id, float Size);
