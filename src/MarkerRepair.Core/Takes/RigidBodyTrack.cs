using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Takes;

/// <summary>
/// A rigid body or bone track: position (metres) and orientation per frame, optional mean marker
/// error (metres), and the markers attached to it. Missing samples are NaN.
/// </summary>
public sealed class RigidBodyTrack
{
    /// <summary>Creates a track of <paramref name="frameCount"/> missing samples.</summary>
    public RigidBodyTrack(string name, string id, RigidBodyKind kind, int frameCount)
    {
        Name = name;
        Id = id;
        Kind = kind;
        Positions = new Vec3[frameCount];
        Array.Fill(Positions, Vec3.Missing);
        Rotations = new Quat[frameCount];
        Array.Fill(Rotations, Quat.Missing);
        MeanErrorMetres = new float[frameCount];
        Array.Fill(MeanErrorMetres, float.NaN);
    }

    /// <summary>Asset name, e.g. <c>RB1</c> or <c>Skeleton:Hip</c>.</summary>
    public string Name { get; }

    /// <summary>The ID text as the source gave it (Motive CSV ID row, NatNet id as decimal).</summary>
    public string Id { get; }

    /// <summary>Rigid body or bone.</summary>
    public RigidBodyKind Kind { get; }

    /// <summary>Parent bone or segment name, when the source states one (Motive CSV Parent row).</summary>
    public string? Parent { get; set; }

    /// <summary>Origin position per frame, metres.</summary>
    public Vec3[] Positions { get; }

    /// <summary>Orientation per frame (X, Y, Z, W).</summary>
    public Quat[] Rotations { get; }

    /// <summary>Mean marker error per frame in metres (NaN where not exported).</summary>
    public float[] MeanErrorMetres { get; }

    /// <summary>True when the export had a Mean Marker Error column for this body.</summary>
    public bool HasMeanError { get; set; }

    /// <summary>The markers attached to this body in the export.</summary>
    public List<AttachedMarkerTrack> Markers { get; } = [];
}
