namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>How a <see cref="NatNetClient"/> receives frames.</summary>
public enum NatNetConnectionType
{
    /// <summary>Frames arrive on the socket that sent CONNECT (kept alive with KEEPALIVE every second).</summary>
    Unicast = 0,

    /// <summary>Frames arrive on the data port from the multicast group; commands still go unicast to the command port.</summary>
    Multicast = 1,
}
