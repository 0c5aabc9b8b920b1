namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_REQUEST (2): a NUL-terminated command string such as "FrameRate" or "SetPlaybackTakeName,take".
/// Some internal requests carry binary bytes (e.g. NatNetLib's "service20,..."): those keep their exact
/// bytes in <see cref="RawPayload"/> so a relay forwards them unchanged.
/// </summary>
/// <param name="Command">The command text (UTF-8 on the wire, no NUL inside).</param>
public sealed record RequestMessage(string Command) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.Request;

    /// <summary>The exact payload when it is not a plain UTF-8 string (written verbatim instead of <see cref="Command"/>); empty otherwise.</summary>
    public ReadOnlyMemory<byte> RawPayload { get; init; }

    /// <summary>Reads the payload (header already removed). A payload without a NUL is taken whole.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out RequestMessage value, out int consumed)
    {
        _ = version;
        var text = NatNetStringPayload.Read(payload, out consumed);
        value = NatNetStringPayload.IsPlainString(payload)
            ? new RequestMessage(text)
            : new RequestMessage(text) { RawPayload = payload.ToArray() };
        consumed = payload.Length;
        return NatNetReadResult.Success;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        if (RawPayload.IsEmpty)
        {
            writer.WriteCString(Command, "Request.Command");
        }
        else
        {
            writer.WriteBytes(RawPayload.Span, "Request.RawPayload");
        }
        return writer.Finish();
    }
}
