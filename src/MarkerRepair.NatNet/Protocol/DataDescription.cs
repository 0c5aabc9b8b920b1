namespace MarkerRepair.NatNet.Protocol;

/// <summary>One entry of NAT_MODELDEF. Subtypes: marker set, rigid body, skeleton, force plate, device, camera, asset, unknown.</summary>
public abstract record DataDescription
{
    /// <summary>The type tag on the wire.</summary>
    public abstract DataDescriptionType Type { get; }
}
