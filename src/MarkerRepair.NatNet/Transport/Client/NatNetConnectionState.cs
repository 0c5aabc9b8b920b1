namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>The state of a <see cref="NatNetClient"/>'s link to its server.</summary>
public enum NatNetConnectionState
{
    /// <summary>Not started, or disposed.</summary>
    Stopped = 0,

    /// <summary>Started; CONNECT sent, no SERVERINFO yet (retried every <see cref="NatNetClientOptions.ConnectRetryInterval"/>).</summary>
    Connecting = 1,

    /// <summary>SERVERINFO received and the server heard from within <see cref="NatNetClientOptions.LostAfter"/>.</summary>
    Connected = 2,

    /// <summary>The server fell silent for longer than <see cref="NatNetClientOptions.LostAfter"/>; CONNECT is being retried.</summary>
    Lost = 3,
}
