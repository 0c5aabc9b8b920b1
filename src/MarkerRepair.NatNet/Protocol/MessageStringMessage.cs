namespace MarkerRepair.NatNet.Protocol;

/// <summary>NAT_MESSAGESTRING (8): a NUL-terminated text message.</summary>
/// <param name="Text">The message text.</param>
public sealed record MessageStringMessage(string Text) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.MessageString;

    /// <summary>Reads the payload (header already removed). A payload without a NUL is taken whole.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out MessageStringMessage value, out int consumed)
    {
        _ = version;
        var text = NatNetStringPayload.Read(payload, out consumed);
        value = new MessageStringMessage(text);
        return NatNetReadResult.Success;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        writer.WriteCString(Text, "MessageString.Text");
        return writer.Finish();
    }
}
