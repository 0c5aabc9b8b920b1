namespace MarkerRepair.NatNet.Protocol;

/// <summary>Fixed sizes of the NatNet wire format.</summary>
public static class NatNetLimits
{
    /// <summary>Bytes of the packet header: uint16 message id, uint16 payload size.</summary>
    public const int HeaderBytes = 4;

    /// <summary>Largest payload of one datagram: NatNet has no fragmentation of its own.</summary>
    public const int MaxPayloadBytes = 65503;

    /// <summary>Largest whole packet (header plus payload). A buffer this large never reports "destination too small".</summary>
    public const int MaxPacketBytes = HeaderBytes + MaxPayloadBytes;

    /// <summary>Bytes of the fixed application-name field of the sender layout (NUL-terminated).</summary>
    public const int SenderNameBytes = 256;

    /// <summary>Bytes of the sender layout: name, application version, NatNet version.</summary>
    public const int SenderBytes = SenderNameBytes + 4 + 4;

    /// <summary>Bytes of the 3.0+ connection info after the sender in SERVERINFO.</summary>
    public const int ConnectionInfoBytes = 8 + 2 + 1 + 4;
}
