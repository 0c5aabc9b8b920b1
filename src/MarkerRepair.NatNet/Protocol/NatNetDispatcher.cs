namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// Identifies a datagram's message and decodes it. Never throws on malformed input: returns the reason
/// (callers count rejections by <see cref="NatNetReadStatus"/>). Frames go into the caller's reusable
/// <see cref="FrameOfData"/>, so a frame allocates nothing.
/// </summary>
public static class NatNetDispatcher
{
    /// <summary>
    /// Decodes <paramref name="datagram"/> (header included) and calls the matching handler method.
    /// Generic so that a struct handler is not boxed.
    /// </summary>
    /// <param name="datagram">The whole UDP payload.</param>
    /// <param name="version">The negotiated NatNet version (only frames and model definitions depend on it).</param>
    /// <param name="frame">The reusable frame to decode NAT_FRAMEOFDATA into.</param>
    /// <param name="handler">Receives the message.</param>
    public static NatNetReadResult Dispatch<THandler>(ReadOnlySpan<byte> datagram, NatNetVersion version, FrameOfData frame, ref THandler handler)
        where THandler : INatNetMessageHandler, allows ref struct
    {
        ArgumentNullException.ThrowIfNull(frame);
        var result = NatNetPacket.TryRead(datagram, out var packet);
        if (!result.IsSuccess)
        {
            return result;
        }
        var payload = packet.Payload;
        switch (packet.MessageId)
        {
            case NatNetMessageId.FrameOfData:
                result = FrameOfData.TryRead(payload, version, frame, out _);
                if (result.IsSuccess)
                {
                    handler.OnFrameOfData(frame);
                }
                return result;
            case NatNetMessageId.ModelDef:
                result = ModelDefinitionsMessage.TryRead(payload, version, out var modelDef, out _);
                if (result.IsSuccess)
                {
                    handler.OnModelDefinitions(modelDef);
                }
                return result;
            case NatNetMessageId.ServerInfo:
                result = ServerInfoMessage.TryRead(payload, version, out var serverInfo, out _);
                if (result.IsSuccess)
                {
                    handler.OnServerInfo(serverInfo);
                }
                return result;
            case NatNetMessageId.Connect:
                result = ConnectMessage.TryRead(payload, version, out var connect, out _);
                if (result.IsSuccess)
                {
                    handler.OnConnect(connect);
                }
                return result;
            case NatNetMessageId.Discovery:
                result = DiscoveryMessage.TryRead(payload, version, out var discovery, out _);
                if (result.IsSuccess)
                {
                    handler.OnDiscovery(discovery);
                }
                return result;
            case NatNetMessageId.Request:
                RequestMessage.TryRead(payload, version, out var request, out _);
                handler.OnRequest(request);
                return NatNetReadResult.Success;
            case NatNetMessageId.Response:
                ResponseMessage.TryRead(payload, version, out var response, out _);
                handler.OnResponse(response);
                return NatNetReadResult.Success;
            case NatNetMessageId.MessageString:
                MessageStringMessage.TryRead(payload, version, out var text, out _);
                handler.OnMessageString(text);
                return NatNetReadResult.Success;
            case NatNetMessageId.EchoRequest:
                result = EchoRequestMessage.TryRead(payload, version, out var echoRequest, out _);
                if (result.IsSuccess)
                {
                    handler.OnEchoRequest(echoRequest);
                }
                return result;
            case NatNetMessageId.EchoResponse:
                result = EchoResponseMessage.TryRead(payload, version, out var echoResponse, out _);
                if (result.IsSuccess)
                {
                    handler.OnEchoResponse(echoResponse);
                }
                return result;
            default:
                if (EmptyMessage.IsEmptyMessageId(packet.MessageId))
                {
                    handler.OnEmpty(new EmptyMessage(packet.MessageId));
                    return NatNetReadResult.Success;
                }
                return NatNetReadResult.Fail(NatNetReadStatus.WrongMessageId, "Packet.MessageId", 0);
        }
    }

    /// <summary>
    /// Decodes <paramref name="datagram"/> (header included) into a message object: the reusable
    /// <paramref name="frame"/> itself for NAT_FRAMEOFDATA (no allocation), a new object otherwise.
    /// </summary>
    /// <param name="datagram">The whole UDP payload.</param>
    /// <param name="version">The negotiated NatNet version.</param>
    /// <param name="frame">The reusable frame to decode NAT_FRAMEOFDATA into.</param>
    /// <param name="message">The decoded message (null on failure). Struct messages are boxed here; use <see cref="Dispatch{THandler}"/> to avoid it.</param>
    /// <param name="unreadPayloadBytes">Bytes of the declared payload the reader did not use (0 for a well-formed message).</param>
    public static NatNetReadResult TryDecode(ReadOnlySpan<byte> datagram, NatNetVersion version, FrameOfData frame, out INatNetMessage? message, out int unreadPayloadBytes)
    {
        ArgumentNullException.ThrowIfNull(frame);
        message = null;
        unreadPayloadBytes = 0;
        var result = NatNetPacket.TryRead(datagram, out var packet);
        if (!result.IsSuccess)
        {
            return result;
        }
        var payload = packet.Payload;
        int consumed;
        switch (packet.MessageId)
        {
            case NatNetMessageId.FrameOfData:
                result = FrameOfData.TryRead(payload, version, frame, out consumed);
                message = frame;
                break;
            case NatNetMessageId.ModelDef:
                result = ModelDefinitionsMessage.TryRead(payload, version, out var modelDef, out consumed);
                message = modelDef;
                break;
            case NatNetMessageId.ServerInfo:
                result = ServerInfoMessage.TryRead(payload, version, out var serverInfo, out consumed);
                message = serverInfo;
                break;
            case NatNetMessageId.Connect:
                result = ConnectMessage.TryRead(payload, version, out var connect, out consumed);
                message = connect;
                break;
            case NatNetMessageId.Discovery:
                result = DiscoveryMessage.TryRead(payload, version, out var discovery, out consumed);
                message = discovery;
                break;
            case NatNetMessageId.Request:
                result = RequestMessage.TryRead(payload, version, out var request, out consumed);
                message = request;
                break;
            case NatNetMessageId.Response:
                result = ResponseMessage.TryRead(payload, version, out var response, out consumed);
                message = response;
                break;
            case NatNetMessageId.MessageString:
                result = MessageStringMessage.TryRead(payload, version, out var text, out consumed);
                message = text;
                break;
            case NatNetMessageId.EchoRequest:
                result = EchoRequestMessage.TryRead(payload, version, out var echoRequest, out consumed);
                message = echoRequest;
                break;
            case NatNetMessageId.EchoResponse:
                result = EchoResponseMessage.TryRead(payload, version, out var echoResponse, out consumed);
                message = echoResponse;
                break;
            default:
                result = EmptyMessage.TryRead(payload, packet.MessageId, out var empty, out consumed);
                message = empty;
                break;
        }
        if (!result.IsSuccess)
        {
            message = null;
            return result;
        }
        unreadPayloadBytes = payload.Length - consumed;
        return result;
    }
}
