namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>Counters of a <see cref="NatNetServer"/>; every member is read atomically and is thread-safe.</summary>
public sealed class NatNetServerStatistics
{
    internal long _framesSent;
    internal long _datagramsSent;
    internal long _framesTooLarge;
    internal long _frameEncodeFailures;
    internal long _sendErrors;
    internal long _clientsConnected;
    internal long _clientsDropped;
    internal long _clientsRefused;
    internal long _requests;
    internal long _unrecognizedRequests;
    internal long _forwardedRequests;
    internal long _echoes;
    internal long _discoveries;

    /// <summary>Frames handed to <see cref="NatNetServer.SendFrame"/> or <see cref="NatNetServer.SendFramePacket"/> and sent to at least the multicast group or one client (or to nobody because nobody listens).</summary>
    public long FramesSent => Interlocked.Read(ref _framesSent);

    /// <summary>Datagrams sent (frames times receivers, plus replies).</summary>
    public long DatagramsSent => Interlocked.Read(ref _datagramsSent);

    /// <summary>Frames not sent because they would exceed one datagram (65,503 payload bytes).</summary>
    public long FramesTooLarge => Interlocked.Read(ref _framesTooLarge);

    /// <summary>Frames not sent because the codec refused them for another reason.</summary>
    public long FrameEncodeFailures => Interlocked.Read(ref _frameEncodeFailures);

    /// <summary>Socket send errors (the datagram was lost; the server carries on).</summary>
    public long SendErrors => Interlocked.Read(ref _sendErrors);

    /// <summary>Unicast clients registered (CONNECT or KEEPALIVE from a new address).</summary>
    public long ClientsConnected => Interlocked.Read(ref _clientsConnected);

    /// <summary>Unicast clients dropped for silence or removed by DISCONNECT.</summary>
    public long ClientsDropped => Interlocked.Read(ref _clientsDropped);

    /// <summary>CONNECTs refused because <see cref="NatNetServerOptions.MaxClients"/> were connected.</summary>
    public long ClientsRefused => Interlocked.Read(ref _clientsRefused);

    /// <summary>NAT_REQUEST messages received.</summary>
    public long Requests => Interlocked.Read(ref _requests);

    /// <summary>Requests answered NAT_UNRECOGNIZED_REQUEST.</summary>
    public long UnrecognizedRequests => Interlocked.Read(ref _unrecognizedRequests);

    /// <summary>Requests forwarded upstream.</summary>
    public long ForwardedRequests => Interlocked.Read(ref _forwardedRequests);

    /// <summary>Echo requests answered.</summary>
    public long Echoes => Interlocked.Read(ref _echoes);

    /// <summary>Discovery requests answered.</summary>
    public long Discoveries => Interlocked.Read(ref _discoveries);

    /// <summary>Malformed datagrams received, by reason.</summary>
    public MalformedPacketCounter Malformed { get; } = new();
}
