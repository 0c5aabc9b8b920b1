namespace MarkerRepair.NatNet.Protocol;

/// <summary>Labeled-marker params bits (int16, NatNet 2.6+).</summary>
[Flags]
public enum LabeledMarkerParams : short
{
    /// <summary>No bit set.</summary>
    None = 0,

    /// <summary>0x01: not measured this frame (the position is a prediction or the last known one).</summary>
    Occluded = 0x01,

    /// <summary>0x02: position solved from the point cloud (a measurement).</summary>
    PointCloudSolved = 0x02,

    /// <summary>0x04: position placed by a model (rigid body or skeleton solve).</summary>
    ModelSolved = 0x04,

    /// <summary>0x08: the marker belongs to a model (asset).</summary>
    HasModel = 0x08,

    /// <summary>0x10: an unlabeled marker.</summary>
    Unlabeled = 0x10,

    /// <summary>0x20: an active (LED) marker.</summary>
    Active = 0x20,
}
