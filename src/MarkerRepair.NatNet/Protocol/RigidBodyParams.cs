namespace MarkerRepair.NatNet.Protocol;

/// <summary>Rigid-body params bits (int16, NatNet 2.6+).</summary>
[Flags]
public enum RigidBodyParams : short
{
    /// <summary>No bit set: not tracked this frame.</summary>
    None = 0,

    /// <summary>Bit 0: the rigid body was tracked successfully this frame.</summary>
    TrackingValid = 0x01,
}
