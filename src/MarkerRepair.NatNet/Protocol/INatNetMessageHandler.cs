namespace MarkerRepair.NatNet.Protocol;

/// <summary>Receives decoded messages from <see cref="NatNetDispatcher.Dispatch{THandler}"/>. Called on the decoding thread.</summary>
public interface INatNetMessageHandler
{
    /// <summary>A frame, decoded into the caller's reusable instance (valid until the next decode into it).</summary>
    void OnFrameOfData(FrameOfData frame);

    /// <summary>Model definitions.</summary>
    void OnModelDefinitions(ModelDefinitionsMessage message);

    /// <summary>Server info (answer to CONNECT or DISCOVERY).</summary>
    void OnServerInfo(ServerInfoMessage message);

    /// <summary>A client's CONNECT.</summary>
    void OnConnect(ConnectMessage message);

    /// <summary>A client's DISCOVERY broadcast.</summary>
    void OnDiscovery(DiscoveryMessage message);

    /// <summary>A request string.</summary>
    void OnRequest(RequestMessage message);

    /// <summary>A response.</summary>
    void OnResponse(ResponseMessage message);

    /// <summary>A message string.</summary>
    void OnMessageString(MessageStringMessage message);

    /// <summary>An echo request.</summary>
    void OnEchoRequest(EchoRequestMessage message);

    /// <summary>An echo response.</summary>
    void OnEchoResponse(EchoResponseMessage message);

    /// <summary>A payload-less message (keep-alive, disconnect, requests for model definitions or a frame, unrecognised request).</summary>
    void OnEmpty(EmptyMessage message);
}
