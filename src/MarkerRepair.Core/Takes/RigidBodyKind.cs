namespace MarkerRepair.Core.Takes;

/// <summary>The kind of a 6-DoF track in a take: a Motive rigid body or a skeleton bone.</summary>
public enum RigidBodyKind
{
    /// <summary>A Motive rigid body ("Rigid Body" columns).</summary>
    RigidBody,

    /// <summary>A skeleton bone ("Bone" columns; has a parent).</summary>
    Bone,
}
