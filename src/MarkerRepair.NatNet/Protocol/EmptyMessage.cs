namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// The messages without payload: REQUEST_MODELDEF (4), REQUEST_FRAMEOFDATA (6), DISCONNECT (9), KEEPALIVE (10),
/// DISCONNECTBYTIMEOUT (11) and UNRECOGNIZED_REQUEST (100). One type for all six, since they differ only by id.
/// </summary>
/// <param name="MessageId">One of the six payload-less ids.</param>
public readonly record struct EmptyMessage(NatNetMessageId MessageId) : INatNetMessage
{
    /// <summary>NAT_REQUEST_MODELDEF.</summary>
    public static EmptyMessage RequestModelDef => new(NatNetMessageId.RequestModelDef);

    /// <summary>NAT_REQUEST_FRAMEOFDATA.</summary>
    public static EmptyMessage RequestFrameOfData => new(NatNetMessageId.RequestFrameOfData);

    /// <summary>NAT_DISCONNECT.</summary>
    public static EmptyMessage Disconnect => new(NatNetMessageId.Disconnect);

    /// <summary>NAT_KEEPALIVE.</summary>
    public static EmptyMessage KeepAlive => new(NatNetMessageId.KeepAlive);

    /// <summary>NAT_DISCONNECTBYTIMEOUT.</summary>
    public static EmptyMessage DisconnectByTimeout => new(NatNetMessageId.DisconnectByTimeout);

    /// <summary>NAT_UNRECOGNIZED_REQUEST.</summary>
    public static EmptyMessage UnrecognizedRequest => new(NatNetMessageId.UnrecognizedRequest);

    /// <summary>True for the six payload-less ids.</summary>
    public static bool IsEmptyMessageId(NatNetMessageId id) => id is NatNetMessageId.RequestModelDef or NatNetMessageId.RequestFrameOfData
        or NatNetMessageId.Disconnect or NatNetMessageId.KeepAlive or NatNetMessageId.DisconnectByTimeout or NatNetMessageId.UnrecognizedRequest;

    /// <summary>
    /// Reads a payload-less message of id <paramref name="messageId"/>. Payload bytes (some clients send a NUL)
    /// are consumed and ignored.
    /// </summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetMessageId messageId, out EmptyMessage value, out int consumed)
    {
        value = new EmptyMessage(messageId);
        consumed = payload.Length;
        return IsEmptyMessageId(messageId)
            ? NatNetReadResult.Success
            : NatNetReadResult.Fail(NatNetReadStatus.WrongMessageId, "EmptyMessage.MessageId", 0);
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        if (!IsEmptyMessageId(MessageId))
        {
            return new NatNetWriteResult(NatNetWriteStatus.InvalidValue, 0, "EmptyMessage.MessageId");
        }
        var writer = new NatNetSpanWriter(destination, MessageId);
        return writer.Finish();
    }
}
