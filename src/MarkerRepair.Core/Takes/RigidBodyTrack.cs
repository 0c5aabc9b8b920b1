using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Takes;

/// <summary>
/// A rigid body or bone track: position (metres) and orientation per frame, optional mean marker
/// error (metres), and the markers attached to it. Missing samples are NaN. The per-frame values are
/// <see cref="FrameSeries{T}"/>: memory is taken only for the stretches of the take that were written.
/// </summary>
public sealed class RigidBodyTrack
{
    /// <summary>Creates a track of <paramref name="frameCount"/> missing samples.</summary>
    public RigidBodyTrack(string name, string id, RigidBodyKind kind, int frameCount)
    {
        Name = name;
        Id = id;
        Kind = kind;
        Positions = new FrameSeries<Vec3>(frameCount, Vec3.Missing);
        Rotations = new FrameSeries<Quat>(frameCount, Quat.Missing);
        MeanErrorMetres = new FrameSeries<float>(frameCount, float.NaN);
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
    public FrameSeries<Vec3> Positions { get; }

    /// <summary>Orientation per frame (X, Y, Z, W).</summary>
    public FrameSeries<Quat> Rotations { get; }

    /// <summary>Mean marker error per frame in metres (NaN where not exported).</summary>
    public FrameSeries<float> MeanErrorMetres { get; }

    /// <summary>True when the export had a Mean Marker Error column for this body.</summary>
    public bool HasMeanError { get; set; }

    /// <summary>The markers attached to this body in the export.</summary>
    public List<AttachedMarkerTrack> Markers { get; } = [];
}
