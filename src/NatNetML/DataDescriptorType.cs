namespace NatNetML;

/// <summary>The kind of a <see cref="DataDescriptor"/> (its <see cref="DataDescriptor.type"/>), the NAT_MODELDEF type tags.</summary>
public enum DataDescriptorType
{
    /// <summary>A <see cref="MarkerSet"/>.</summary>
    eMarkerSetData = 0,

    /// <summary>A <see cref="RigidBody"/>.</summary>
    eRigidbodyData = 1,

    /// <summary>A <see cref="Skeleton"/>.</summary>
    eSkeletonData = 2,

    /// <summary>A <see cref="ForcePlate"/>.</summary>
    eForcePlateData = 3,

    /// <summary>A <see cref="Device"/>.</summary>
    eDeviceData = 4,

    /// <summary>A <see cref="Camera"/>.</summary>
    eCameraData = 5,
}
