namespace MarkerRepair.NatNet.Protocol;

/// <summary>NAT_ECHORESPONSE (13): the echoed client timestamp and the server's receive time (server clock ticks, see <see cref="NatNetConnectionInfo.HighResClockFrequency"/>).</summary>
/// <param name="RequestTimestamp">The <see cref="EchoRequestMessage.ClientTimestamp"/> echoed back.</param>
/// <param name="ServerTimestamp">When the server received the request, in server clock ticks.</param>
public readonly record struct EchoResponseMessage(long RequestTimestamp, long ServerTimestamp) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.EchoResponse;

    /// <summary>Reads the payload (header already removed).</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out EchoResponseMessage value, out int consumed)
    {
        _ = version;
        var reader = new NatNetSpanReader(payload);
        var request = reader.ReadInt64("EchoResponse.RequestTimestamp");
        var server = reader.ReadInt64("EchoResponse.ServerTimestamp");
        value = new EchoResponseMessage(request, server);
        consumed = reader.Position;
        return reader.Result;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        writer.WriteInt64(RequestTimestamp, "EchoResponse.RequestTimestamp");
        writer.WriteInt64(ServerTimestamp, "EchoResponse.ServerTimestamp");
        return writer.Finish();
    }
}
