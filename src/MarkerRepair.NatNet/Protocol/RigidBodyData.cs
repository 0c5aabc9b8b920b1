using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A rigid body (or skeleton bone, or asset rigid body) in a frame. Position in the stream's units
/// (Motive default: metres), orientation as a unit quaternion X, Y, Z, W; Motive axes (Y-up, right-handed).
/// </summary>
/// <param name="Id">Rigid-body id (for skeleton bones and asset rigid bodies: the id exactly as the server sends it).</param>
/// <param name="Position">Position of the pivot.</param>
/// <param name="Orientation">Orientation (X, Y, Z, W).</param>
/// <param name="MeanError">Mean marker error, stream units (2.0+).</param>
/// <param name="Params">Params bits (2.6+): tracking valid.</param>
/// <param name="FirstLegacyMarker">2.x only: index of its first marker in <see cref="FrameOfData.RigidBodyMarkers"/>.</param>
/// <param name="LegacyMarkerCount">2.x only: number of markers carried inside the rigid body (0 in 3.0+).</param>
public readonly record struct RigidBodyData(
    int Id,
    Vector3 Position,
    Quaternion Orientation,
    float MeanError,
    RigidBodyParams Params,
    int FirstLegacyMarker = 0,
    int LegacyMarkerCount = 0)
{
    /// <summary>True when the tracking-valid bit is set.</summary>
    public bool TrackingValid => (Params & RigidBodyParams.TrackingValid) != 0;
}
