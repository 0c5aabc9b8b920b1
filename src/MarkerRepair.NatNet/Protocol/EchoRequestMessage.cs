namespace MarkerRepair.NatNet.Protocol;

/// <summary>NAT_ECHOREQUEST (12): the client's timestamp (int64, in the client's own clock ticks), echoed back for clock sync.</summary>
/// <param name="ClientTimestamp">The client's send time, in its own clock ticks.</param>
public readonly record struct EchoRequestMessage(long ClientTimestamp) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.EchoRequest;

    /// <summary>Reads the payload (header already removed).</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out EchoRequestMessage value, out int consumed)
    {
        _ = version;
        var reader = new NatNetSpanReader(payload);
        var stamp = reader.ReadInt64("EchoRequest.ClientTimestamp");
        value = new EchoRequestMessage(stamp);
        consumed = reader.Position;
        return reader.Result;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        writer.WriteInt64(ClientTimestamp, "EchoRequest.ClientTimestamp");
        return writer.Finish();
    }
}
