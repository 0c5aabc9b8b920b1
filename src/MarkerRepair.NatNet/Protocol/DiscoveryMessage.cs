namespace MarkerRepair.NatNet.Protocol;

/// <summary>NAT_DISCOVERY (14), broadcast by a client to port 1510: the sender block (264 bytes). Servers answer with SERVERINFO.</summary>
/// <param name="Sender">The client's name and versions.</param>
public sealed record DiscoveryMessage(NatNetSender Sender) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.Discovery;

    /// <summary>Reads the payload (header already removed); any bytes after the sender block are consumed as padding.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out DiscoveryMessage value, out int consumed)
    {
        _ = version;
        value = null!;
        consumed = 0;
        var reader = new NatNetSpanReader(payload);
        var sender = NatNetSender.Read(ref reader);
        if (reader.Failed)
        {
            return reader.Result;
        }
        value = new DiscoveryMessage(sender);
        consumed = payload.Length;
        return NatNetReadResult.Success;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        Sender.Write(ref writer);
        return writer.Finish();
    }
}
