namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>Counters of a <see cref="NatNetClient"/>; thread-safe reads.</summary>
public sealed class NatNetClientStatistics
{
    internal long _packets;
    internal long _foreignPackets;
    internal long _frames;
    internal long _framesWithoutVersion;
    internal long _modelDefinitions;
    internal long _serverInfos;
    internal long _echoSamples;
    internal long _sendErrors;
    internal long _handlerErrors;
    internal long _requestsTimedOut;

    /// <summary>Datagrams received from the server (any kind, malformed included).</summary>
    public long Packets => Interlocked.Read(ref _packets);

    /// <summary>Datagrams from other addresses, ignored.</summary>
    public long ForeignPackets => Interlocked.Read(ref _foreignPackets);

    /// <summary>Frames decoded and handed to <see cref="NatNetClient.FrameReceived"/>.</summary>
    public long Frames => Interlocked.Read(ref _frames);

    /// <summary>Frames dropped because no version was known yet (no SERVERINFO, no <see cref="NatNetClientOptions.AssumedVersion"/>).</summary>
    public long FramesWithoutVersion => Interlocked.Read(ref _framesWithoutVersion);

    /// <summary>MODELDEF messages decoded.</summary>
    public long ModelDefinitions => Interlocked.Read(ref _modelDefinitions);

    /// <summary>SERVERINFO messages decoded.</summary>
    public long ServerInfos => Interlocked.Read(ref _serverInfos);

    /// <summary>Echo pairs used for the clock sync.</summary>
    public long EchoSamples => Interlocked.Read(ref _echoSamples);

    /// <summary>Socket send errors.</summary>
    public long SendErrors => Interlocked.Read(ref _sendErrors);

    /// <summary>Exceptions thrown by event handlers (caught; the receive loop carries on).</summary>
    public long HandlerErrors => Interlocked.Read(ref _handlerErrors);

    /// <summary>Requests that got no answer.</summary>
    public long RequestsTimedOut => Interlocked.Read(ref _requestsTimedOut);

    /// <summary>Malformed datagrams, by reason.</summary>
    public MalformedPacketCounter Malformed { get; } = new();
}
