namespace MarkerRepair.NatNet.Protocol;

/// <summary>The 4.x connect options that follow the sender in CONNECT.</summary>
/// <param name="SubscribedDataOnly">True when the client asks only for data it subscribed to.</param>
/// <param name="BitstreamVersion">The NatNet version the client asks the server to stream (0.0.0.0: the server's own).</param>
public readonly record struct NatNetConnectOptions(bool SubscribedDataOnly, NatNetVersion BitstreamVersion)
{
    /// <summary>Bytes on the wire, including one padding byte.</summary>
    internal const int WireBytes = 6;

    /// <summary>Bytes needed to read the options (without padding).</summary>
    internal const int MinimumBytes = 5;
}
