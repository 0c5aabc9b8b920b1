namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>The asset type of a Motive CSV column (the ",Type" header row).</summary>
internal enum MotiveColumnType
{
    /// <summary>A type this reader does not model; the column is skipped.</summary>
    Unknown,

    /// <summary>"Marker": a reconstructed marker, Position X, Y, Z.</summary>
    Marker,

    /// <summary>"Rigid Body": Rotation, Position, Mean Marker Error.</summary>
    RigidBody,

    /// <summary>"Rigid Body Marker": the expected marker of a rigid body, Position and Marker Quality.</summary>
    RigidBodyMarker,

    /// <summary>"Bone": a skeleton segment, like a rigid body, with a parent.</summary>
    Bone,

    /// <summary>"Bone Marker": the expected marker of a bone, like a rigid body marker.</summary>
    BoneMarker,
}
