namespace MarkerRepair.NatNet.Capture;

/// <summary>One captured link-layer packet from an enhanced, simple or obsolete packet block.</summary>
/// <param name="InterfaceId">Index of the interface description block in its section.</param>
/// <param name="LinkType">The interface's link type.</param>
/// <param name="Timestamp">Capture time (UTC); <see cref="DateTimeOffset.MinValue"/> for simple packet blocks, which carry none.</param>
/// <param name="Data">The captured bytes (possibly shorter than <paramref name="OriginalLength"/>).</param>
/// <param name="OriginalLength">The packet's length on the wire.</param>
/// <param name="BlockOffset">Byte offset of the block in the file (for error messages).</param>
public readonly record struct PcapngPacket(int InterfaceId, PcapngLinkType LinkType, DateTimeOffset Timestamp, ReadOnlyMemory<byte> Data, int OriginalLength, long BlockOffset);
