using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>Configuration of a <see cref="NatNetServer"/>. Defaults are Motive's.</summary>
public sealed record NatNetServerOptions
{
    /// <summary>The default command port (1510).</summary>
    public const int DefaultCommandPort = 1510;

    /// <summary>The default data port (1511).</summary>
    public const int DefaultDataPort = 1511;

    /// <summary>Motive's default multicast group, 239.255.42.99.</summary>
    public static IPAddress DefaultMulticastGroup { get; } = IPAddress.Parse("239.255.42.99");

    /// <summary>The local address both sockets bind (default all interfaces, as Motive does).</summary>
    public IPAddress Address { get; init; } = IPAddress.Any;

    /// <summary>Command port: CONNECT, requests, SERVERINFO and MODELDEF replies. 0 lets the OS choose (tests).</summary>
    public int CommandPort { get; init; } = DefaultCommandPort;

    /// <summary>Data port: frames are sent from it (vendor clients only accept frames whose source port is the data port)
    /// and, with multicast, to it. 0 lets the OS choose (tests).</summary>
    public int DataPort { get; init; } = DefaultDataPort;

    /// <summary>Let other sockets share the data port (SO_REUSEADDR), as multicast clients on the same machine must
    /// (they bind the data port to receive the group). Null (default): on when <see cref="Mode"/> includes multicast,
    /// off for unicast only, so that a port taken by another program is reported.</summary>
    public bool? ReuseDataPort { get; init; }

    /// <summary>Unicast, multicast or both.</summary>
    public NatNetStreamingMode Mode { get; init; } = NatNetStreamingMode.Both;

    /// <summary>The multicast group frames are sent to.</summary>
    public IPAddress MulticastGroup { get; init; } = DefaultMulticastGroup;

    /// <summary>The destination port of multicast frames; null: the bound data port.</summary>
    public int? MulticastPort { get; init; }

    /// <summary>The local interface (its address) multicast is sent from; null: <see cref="Address"/>, or the OS default when that is Any.</summary>
    public IPAddress? MulticastInterface { get; init; }

    /// <summary>Multicast time-to-live (1: the local network only).</summary>
    public int MulticastTimeToLive { get; init; } = 1;

    /// <summary>The NatNet version spoken (SERVERINFO, frame and model layouts); null: 4.1 until the host sets
    /// <see cref="NatNetServer.Version"/> (the relay sets the upstream's).</summary>
    public NatNetVersion? NatNetVersion { get; init; }

    /// <summary>Application name in SERVERINFO.</summary>
    public string AppName { get; init; } = "MarkerRepair";

    /// <summary>Application version in SERVERINFO; null: this assembly's version.</summary>
    public NatNetVersion? AppVersion { get; init; }

    /// <summary>A unicast client not heard from (CONNECT or KEEPALIVE) for this long is dropped.</summary>
    public TimeSpan ClientTimeout { get; init; } = TimeSpan.FromSeconds(10);

    /// <summary>
    /// With <see cref="NatNetStreamingMode.Both"/>, whether a CONNECT alone registers a unicast client. Off by
    /// default: multicast clients send CONNECT too but never KEEPALIVE, so in Both mode a client becomes a unicast
    /// subscriber with its first KEEPALIVE (vendor unicast clients send one every second) and multicast clients
    /// do not get every frame twice. With <see cref="NatNetStreamingMode.Unicast"/> CONNECT always registers.
    /// </summary>
    public bool RegisterOnConnectWhenMulticast { get; init; }

    /// <summary>Most unicast clients at once; further CONNECTs are refused (counted).</summary>
    public int MaxClients { get; init; } = 64;

    /// <summary>When true, requests that would change Motive are passed to <see cref="Forwarder"/>; otherwise answered UNRECOGNIZED.</summary>
    public bool AllowForwarding { get; init; }

    /// <summary>Forwards Motive-changing requests upstream (the relay sets it); used only with <see cref="AllowForwarding"/>.</summary>
    public NatNetRequestForwarder? Forwarder { get; init; }

    /// <summary>How long a forwarded request may take before the client is answered UNRECOGNIZED.</summary>
    public TimeSpan ForwardTimeout { get; init; } = TimeSpan.FromSeconds(3);

    /// <summary>The host's own request answers, tried first.</summary>
    public NatNetRequestHandler? RequestHandler { get; init; }

    /// <summary>Log messages (client joined/dropped, frame too large, ...).</summary>
    public NatNetLogHandler? Log { get; init; }

    /// <summary>Clock for client timeouts and SERVERINFO/echo stamps; null: <see cref="TimeProvider.System"/>.</summary>
    public TimeProvider? Time { get; init; }
}
