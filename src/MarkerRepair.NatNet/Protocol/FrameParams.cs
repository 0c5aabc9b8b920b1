namespace MarkerRepair.NatNet.Protocol;

/// <summary>Frame-level params bits (int16 near the end of a frame, NatNet 2.6+).</summary>
[Flags]
public enum FrameParams : short
{
    /// <summary>No bit set.</summary>
    None = 0,

    /// <summary>Bit 0: Motive is recording this frame.</summary>
    Recording = 0x01,

    /// <summary>Bit 1: the list of tracked models changed; clients should request model definitions again.</summary>
    TrackedModelsChanged = 0x02,
}
