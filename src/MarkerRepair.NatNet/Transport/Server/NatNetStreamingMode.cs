namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>Where a <see cref="NatNetServer"/> sends frames.</summary>
[Flags]
public enum NatNetStreamingMode
{
    /// <summary>To every unicast client, at the address and port its CONNECT or KEEPALIVE came from.</summary>
    Unicast = 1,

    /// <summary>To the multicast group on the data port.</summary>
    Multicast = 2,

    /// <summary>Both (the default, as the issue asks for <c>serve</c> without --unicast/--multicast).</summary>
    Both = Unicast | Multicast,
}
