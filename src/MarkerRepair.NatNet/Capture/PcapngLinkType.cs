namespace MarkerRepair.NatNet.Capture;

/// <summary>The link-layer types (LINKTYPE_*) whose packets the UDP extractor understands.</summary>
public enum PcapngLinkType : ushort
{
    /// <summary>BSD loopback: 4-byte address family in the capturing host's byte order.</summary>
    Null = 0,

    /// <summary>Ethernet II (with optional 802.1Q tags).</summary>
    Ethernet = 1,

    /// <summary>Raw IP (no link header).</summary>
    Raw = 101,

    /// <summary>OpenBSD loopback: 4-byte address family, big-endian.</summary>
    Loop = 108,

    /// <summary>Linux cooked capture v1 (16-byte header).</summary>
    LinuxSll = 113,

    /// <summary>Raw IPv4.</summary>
    Ipv4 = 228,

    /// <summary>Raw IPv6.</summary>
    Ipv6 = 229,

    /// <summary>Linux cooked capture v2 (20-byte header).</summary>
    LinuxSll2 = 276,
}
