namespace NatNetML;

/// <summary>What the server said about itself in SERVERINFO (filled by <see cref="NatNetClientML.GetServerDescription"/>).</summary>
public sealed class ServerDescription
{
    /// <summary>True when a server answered.</summary>
    public bool HostPresent { get; set; }

    /// <summary>The host's name (NatNet does not send it; the address text is given instead).</summary>
    public string HostComputerName { get; set; } = string.Empty;

    /// <summary>The server's IPv4 address bytes.</summary>
    public byte[] HostComputerAddress { get; set; } = new byte[4];

    /// <summary>The server application ("Motive", "MarkerRepair").</summary>
    public string HostApp { get; set; } = string.Empty;

    /// <summary>The application's version, 4 bytes major first.</summary>
    public byte[] HostAppVersion { get; set; } = new byte[4];

    /// <summary>The NatNet version the server speaks, 4 bytes major first.</summary>
    public byte[] NatNetVersion { get; set; } = new byte[4];

    /// <summary>The server's high-resolution clock, ticks per second (NatNet 3.0+; 0 before).</summary>
    public ulong HighResClockFrequency { get; set; }

    /// <summary>True when the connection fields below were sent (NatNet 3.0+).</summary>
    public bool bConnectionInfoValid { get; set; }

    /// <summary>The server's data port.</summary>
    public ushort ConnectionDataPort { get; set; }

    /// <summary>True when the server streams multicast.</summary>
    public bool ConnectionMulticast { get; set; }

    /// <summary>The multicast group, 4 bytes.</summary>
    public byte[] ConnectionMulticastAddress { get; set; } = new byte[4];
}
