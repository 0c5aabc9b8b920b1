namespace NatNetML;

/// <summary>One model definition: cast to <see cref="MarkerSet"/>, <see cref="RigidBody"/>, <see cref="Skeleton"/>,
/// <see cref="ForcePlate"/>, <see cref="Device"/> or <see cref="Camera"/> according to <see cref="type"/>.</summary>
public abstract class DataDescriptor
{
    /// <summary>The kind, as an int (compare with <c>(int)DataDescriptorType.eMarkerSetData</c> ...).</summary>
    public int type { get; protected set; }
}
