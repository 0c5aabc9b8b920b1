using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Takes;

/// <summary>
/// A marker that belongs to a rigid body or bone in a Motive export ("Rigid Body Marker" and
/// "Bone Marker" columns: the expected marker position from the asset, with a quality).
/// Positions in metres, one per frame, <see cref="Vec3.Missing"/> where absent.
/// </summary>
public sealed class AttachedMarkerTrack
{
    /// <summary>Creates a track of <paramref name="frameCount"/> missing samples.</summary>
    public AttachedMarkerTrack(string name, string id, int frameCount)
    {
        Name = name;
        Id = id;
        Positions = new Vec3[frameCount];
        Array.Fill(Positions, Vec3.Missing);
        Quality = new float[frameCount];
        Array.Fill(Quality, float.NaN);
    }

    /// <summary>Column name, e.g. <c>RB1:Marker1</c>.</summary>
    public string Name { get; }

    /// <summary>The ID row's text, kept verbatim.</summary>
    public string Id { get; }

    /// <summary>Position per frame in metres.</summary>
    public Vec3[] Positions { get; }

    /// <summary>Marker Quality per frame (0..1), NaN where absent or not exported.</summary>
    public float[] Quality { get; }

    /// <summary>True when the export had a Marker Quality column for this marker.</summary>
    public bool HasQuality { get; set; }
}
