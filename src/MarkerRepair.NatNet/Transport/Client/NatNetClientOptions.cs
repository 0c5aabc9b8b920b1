using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>Configuration of a <see cref="NatNetClient"/>. Defaults are Motive's.</summary>
public sealed record NatNetClientOptions
{
    /// <summary>The server's address (where commands are sent).</summary>
    public IPAddress ServerAddress { get; init; } = IPAddress.Loopback;

    /// <summary>The server's command port (1510).</summary>
    public int ServerCommandPort { get; init; } = 1510;

    /// <summary>The local address to bind and, for multicast, the interface to join the group on (Any: the OS chooses).</summary>
    public IPAddress LocalAddress { get; init; } = IPAddress.Any;

    /// <summary>Unicast (default) or multicast.</summary>
    public NatNetConnectionType ConnectionType { get; init; } = NatNetConnectionType.Unicast;

    /// <summary>The multicast group (239.255.42.99).</summary>
    public IPAddress MulticastGroup { get; init; } = IPAddress.Parse("239.255.42.99");

    /// <summary>The data port to listen on for multicast frames (1511).</summary>
    public int DataPort { get; init; } = 1511;

    /// <summary>Application name sent in CONNECT.</summary>
    public string AppName { get; init; } = "MarkerRepair";

    /// <summary>The bitstream version asked for in a 4.x CONNECT; null: the server's own.</summary>
    public NatNetVersion? RequestedVersion { get; init; }

    /// <summary>Version used to decode frames that arrive before any SERVERINFO (multicast listening
    /// without an answering server); null: such frames are dropped (counted).</summary>
    public NatNetVersion? AssumedVersion { get; init; }

    /// <summary>KEEPALIVE period (unicast).</summary>
    public TimeSpan KeepAliveInterval { get; init; } = TimeSpan.FromSeconds(1);

    /// <summary>Echo (clock sync and liveness) period.</summary>
    public TimeSpan EchoInterval { get; init; } = TimeSpan.FromSeconds(1);

    /// <summary>Silence after which the server counts as lost (must stay below 2 s).</summary>
    public TimeSpan LostAfter { get; init; } = TimeSpan.FromSeconds(1.5);

    /// <summary>CONNECT retry period while connecting or lost.</summary>
    public TimeSpan ConnectRetryInterval { get; init; } = TimeSpan.FromMilliseconds(250);

    /// <summary>Retry period of a model definition request that got no answer.</summary>
    public TimeSpan ModelDefinitionsRetryInterval { get; init; } = TimeSpan.FromSeconds(1);

    /// <summary>Period of the client's housekeeping timer.</summary>
    public TimeSpan TickInterval { get; init; } = TimeSpan.FromMilliseconds(50);

    /// <summary>Log messages (connected, lost, resumed).</summary>
    public NatNetLogHandler? Log { get; init; }

    /// <summary>Clock for timers and frame stamps; null: <see cref="TimeProvider.System"/>.</summary>
    public TimeProvider? Time { get; init; }
}
