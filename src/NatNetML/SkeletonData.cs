namespace NatNetML;

/// <summary>A skeleton in a frame: its id and bones (<see cref="RigidBodies"/>, the first <see cref="nRigidBodies"/> valid).</summary>
public sealed class SkeletonData
{
    /// <summary>Skeleton id.</summary>
    public int ID { get; set; }

    /// <summary>Number of bones in use.</summary>
    public int nRigidBodies { get; set; }

    /// <summary>The bones (the array may be longer than <see cref="nRigidBodies"/>).</summary>
    public RigidBodyData[] RigidBodies { get; set; } = [];
}
