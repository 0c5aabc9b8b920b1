namespace MarkerRepair.NatNet.Protocol;

/// <summary>The type tag of a data description in NAT_MODELDEF.</summary>
public enum DataDescriptionType
{
    /// <summary>0: a marker set (name and marker names).</summary>
    MarkerSet = 0,

    /// <summary>1: a rigid body.</summary>
    RigidBody = 1,

    /// <summary>2: a skeleton (2.1+).</summary>
    Skeleton = 2,

    /// <summary>3: a force plate (2.9+).</summary>
    ForcePlate = 3,

    /// <summary>4: a device such as an analog DAQ (2.11+).</summary>
    Device = 4,

    /// <summary>5: a camera (written from 3.0).</summary>
    Camera = 5,

    /// <summary>6: an asset (4.1+).</summary>
    Asset = 6,
}
