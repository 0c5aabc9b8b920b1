namespace NatNetML;

/// <summary>A rigid body (or skeleton bone) in a frame: position in metres, orientation as a unit quaternion (qx, qy, qz, qw); Motive axes (Y-up).</summary>
public sealed class RigidBodyData
{
    /// <summary>Streaming id (bones: <c>skeleton &lt;&lt; 16 | bone</c> in NatNet 3.0+).</summary>
    public int ID { get; set; }

    /// <summary>X, metres.</summary>
    public float x { get; set; }

    /// <summary>Y (up), metres.</summary>
    public float y { get; set; }

    /// <summary>Z, metres.</summary>
    public float z { get; set; }

    /// <summary>Quaternion X.</summary>
    public float qx { get; set; }

    /// <summary>Quaternion Y.</summary>
    public float qy { get; set; }

    /// <summary>Quaternion Z.</summary>
    public float qz { get; set; }

    /// <summary>Quaternion W (scalar).</summary>
    public float qw { get; set; }

    /// <summary>Mean marker error, metres.</summary>
    public float MeanError { get; set; }

    /// <summary>True when tracked this frame (params bit 0).</summary>
    public bool Tracked { get; set; }

    internal void CopyFrom(RigidBodyData other)
    {
        ID = other.ID;
        x = other.x;
        y = other.y;
        z = other.z;
        qx = other.qx;
        qy = other.qy;
        qz = other.qz;
        qw = other.qw;
        MeanError = other.MeanError;
        Tracked = other.Tracked;
    }
}
