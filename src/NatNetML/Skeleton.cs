namespace NatNetML;

/// <summary>A skeleton definition: name, id and bones.</summary>
public sealed class Skeleton : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public Skeleton() => type = (int)DataDescriptorType.eSkeletonData;

    /// <summary>Name.</summary>
    public string Name { get; set; } = string.Empty;

    /// <summary>Skeleton id.</summary>
    public int ID { get; set; }

    /// <summary>Number of bones.</summary>
    public int nRigidBodies { get; set; }

    /// <summary>Bone definitions.</summary>
    public RigidBody[] RigidBodies { get; set; } = [];
}
