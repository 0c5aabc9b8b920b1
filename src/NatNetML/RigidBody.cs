namespace NatNetML;

/// <summary>A rigid body (or bone) definition: name, id, parent, offset from the parent (metres) and markers (offsets in the body frame, metres).</summary>
public sealed class RigidBody : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public RigidBody() => type = (int)DataDescriptorType.eRigidbodyData;

    /// <summary>Name.</summary>
    public string Name { get; set; } = string.Empty;

    /// <summary>Streaming id.</summary>
    public int ID { get; set; }

    /// <summary>Parent id (-1: none).</summary>
    public int parentID { get; set; }

    /// <summary>Offset from the parent, X, metres.</summary>
    public float offsetx { get; set; }

    /// <summary>Offset from the parent, Y, metres.</summary>
    public float offsety { get; set; }

    /// <summary>Offset from the parent, Z, metres.</summary>
    public float offsetz { get; set; }

    /// <summary>Number of markers.</summary>
    public int nMarkers { get; set; }

    /// <summary>Marker offsets from the pivot: [marker, axis 0..2], metres.</summary>
    public float[,] MarkerPositions { get; set; } = new float[0, 3];

    /// <summary>Active labels of the markers (0 for passive).</summary>
    public int[] MarkerRequiredLabels { get; set; } = [];

    /// <summary>Marker names (NatNet 4.0+; empty strings before).</summary>
    public string[] MarkerNames { get; set; } = [];
}
