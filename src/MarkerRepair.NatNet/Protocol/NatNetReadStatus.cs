namespace MarkerRepair.NatNet.Protocol;

/// <summary>Why a read failed (or <see cref="Ok"/>).</summary>
public enum NatNetReadStatus
{
    /// <summary>The message was read.</summary>
    Ok = 0,

    /// <summary>The input ended before the field.</summary>
    Truncated,

    /// <summary>A count is negative or larger than the remaining bytes could hold.</summary>
    InvalidCount,

    /// <summary>A field holds an impossible value (unterminated string, bad UTF-8, bad size).</summary>
    InvalidValue,

    /// <summary>A 4.1+ section byte count disagrees with the bytes its section used.</summary>
    SectionSizeMismatch,

    /// <summary>The header's payload size is larger than the datagram.</summary>
    PayloadSizeMismatch,

    /// <summary>The packet's message id is not the one this reader decodes, or is unknown.</summary>
    WrongMessageId,

    /// <summary>The negotiated version has no layout here (below 2.0 or above 4.x).</summary>
    UnsupportedVersion,
}
