namespace NatNetML;

/// <summary>How <see cref="NatNetClientML"/> receives frames.</summary>
public enum ConnectionType
{
    /// <summary>From the server's multicast group on its data port (commands still go unicast).</summary>
    Multicast = 0,

    /// <summary>On the socket that sent CONNECT, kept alive with KEEPALIVE.</summary>
    Unicast = 1,
}
