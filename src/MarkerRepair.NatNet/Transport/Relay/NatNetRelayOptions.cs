using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>Configuration of a <see cref="NatNetRelay"/>.</summary>
public sealed record NatNetRelayOptions
{
    /// <summary>How to reach the upstream server (Motive).</summary>
    public NatNetClientOptions Upstream { get; init; } = new();

    /// <summary>How to serve the repaired stream. When its <see cref="NatNetServerOptions.NatNetVersion"/> is null the
    /// server speaks the upstream's version once known. Its Forwarder is set by the relay.</summary>
    public NatNetServerOptions Downstream { get; init; } = new();

    /// <summary>The frame transform; null: <see cref="PassThroughFrameProcessor"/>.</summary>
    public IFrameProcessor? Processor { get; init; }

    /// <summary>When set, every raw upstream packet is written here with its receive time (<c>--record</c>).</summary>
    public string? RecordPath { get; init; }

    /// <summary>Forward Motive-changing requests (recording, timeline) from downstream clients upstream.</summary>
    public bool AllowForwarding { get; init; }

    /// <summary>Timeout of a forwarded request and of the relay's own upstream queries.</summary>
    public TimeSpan UpstreamRequestTimeout { get; init; } = TimeSpan.FromSeconds(2);

    /// <summary>Log messages of the relay, its client and its server (unless they have their own).</summary>
    public NatNetLogHandler? Log { get; init; }

    /// <summary>Clock for everything (latency ticks included); null: <see cref="TimeProvider.System"/>.</summary>
    public TimeProvider? Time { get; init; }
}
