using System.Numerics;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.NatNet.Repair;

/// <summary>Our double-precision geometry as NatNet's single-precision wire values (metres, the stream's axes).</summary>
internal static class WireValues
{
    /// <summary>A position or offset as the wire's float triple.</summary>
    public static Vector3 ToVector3(Vec3 p) => new((float)p.X, (float)p.Y, (float)p.Z);

    /// <summary>A rotation as the wire's float quaternion (x, y, z, w).</summary>
    public static Quaternion ToQuaternion(Quat q) => new((float)q.X, (float)q.Y, (float)q.Z, (float)q.W);
}
