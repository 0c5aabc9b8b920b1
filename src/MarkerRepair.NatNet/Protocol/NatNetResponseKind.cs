namespace MarkerRepair.NatNet.Protocol;

/// <summary>What a NAT_RESPONSE carries.</summary>
public enum NatNetResponseKind
{
    /// <summary>A NUL-terminated string (e.g. the answer to "CurrentMode" or a "Bitstream" reply).</summary>
    Text = 0,

    /// <summary>A 4-byte value: an int32 or the bits of a float32 (e.g. "FrameRate" answers 120.0f).</summary>
    Value = 1,

    /// <summary>Other bytes (e.g. Motive's reply to NatNetLib's internal "service" requests), kept verbatim.</summary>
    Binary = 2,
}
