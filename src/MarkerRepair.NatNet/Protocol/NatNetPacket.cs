using System.Buffers.Binary;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A view of one received datagram: the header (uint16 message id, uint16 payload size, little-endian)
/// and the payload it declares. Bytes after the declared payload (some clients append a NUL) are
/// reported in <see cref="TrailingBytes"/>, not treated as an error. Allocation-free.
/// </summary>
public readonly ref struct NatNetPacket
{
    private NatNetPacket(NatNetMessageId messageId, ReadOnlySpan<byte> payload, int trailingBytes)
    {
        MessageId = messageId;
        Payload = payload;
        TrailingBytes = trailingBytes;
    }

    /// <summary>The message id from the header (possibly not a defined <see cref="NatNetMessageId"/>).</summary>
    public NatNetMessageId MessageId { get; }

    /// <summary>The payload, exactly as long as the header declares.</summary>
    public ReadOnlySpan<byte> Payload { get; }

    /// <summary>Bytes of the datagram after the declared payload.</summary>
    public int TrailingBytes { get; }

    /// <summary>True when <see cref="MessageId"/> is a message this codec knows.</summary>
    public bool IsKnownMessage => IsKnown(MessageId);

    /// <summary>Reads the header of <paramref name="datagram"/>; fails when it is shorter than the header or the declared payload.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> datagram, out NatNetPacket packet)
    {
        packet = default;
        if (datagram.Length < NatNetLimits.HeaderBytes)
        {
            return NatNetReadResult.Fail(NatNetReadStatus.Truncated, "Packet.Header", datagram.Length);
        }
        var id = (NatNetMessageId)BinaryPrimitives.ReadUInt16LittleEndian(datagram);
        int size = BinaryPrimitives.ReadUInt16LittleEndian(datagram[2..]);
        if (size > datagram.Length - NatNetLimits.HeaderBytes)
        {
            return NatNetReadResult.Fail(NatNetReadStatus.PayloadSizeMismatch, "Packet.PayloadSize", 2);
        }
        packet = new NatNetPacket(id, datagram.Slice(NatNetLimits.HeaderBytes, size), datagram.Length - NatNetLimits.HeaderBytes - size);
        return NatNetReadResult.Success;
    }

    /// <summary>The message id of a datagram, or null when it is shorter than a header.</summary>
    public static NatNetMessageId? Identify(ReadOnlySpan<byte> datagram) =>
        datagram.Length < 2 ? null : (NatNetMessageId)BinaryPrimitives.ReadUInt16LittleEndian(datagram);

    /// <summary>True for the message ids of NatNet 2.5 to 4.2.</summary>
    public static bool IsKnown(NatNetMessageId id) =>
        id is >= NatNetMessageId.Connect and <= NatNetMessageId.Discovery or NatNetMessageId.UnrecognizedRequest;
}
