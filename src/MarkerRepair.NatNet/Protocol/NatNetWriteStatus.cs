namespace MarkerRepair.NatNet.Protocol;

/// <summary>Why a write failed (or <see cref="Ok"/>).</summary>
public enum NatNetWriteStatus
{
    /// <summary>The packet was written.</summary>
    Ok = 0,

    /// <summary>The caller's buffer is too small (give <see cref="NatNetLimits.MaxPacketBytes"/> bytes to avoid this).</summary>
    DestinationTooSmall,

    /// <summary>The payload would exceed <see cref="NatNetLimits.MaxPayloadBytes"/>: reported, never truncated.</summary>
    PayloadTooLarge,

    /// <summary>A value cannot be encoded (a string with a NUL or too long for its field, inconsistent ranges).</summary>
    InvalidValue,

    /// <summary>The negotiated version has no layout here.</summary>
    UnsupportedVersion,
}
