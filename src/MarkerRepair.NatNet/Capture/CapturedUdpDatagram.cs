using System.Net;

namespace MarkerRepair.NatNet.Capture;

/// <summary>A UDP datagram recovered from a capture, with its capture time and endpoints.</summary>
/// <param name="Timestamp">Capture time (UTC) of the (last fragment of the) packet.</param>
/// <param name="Source">Source address and port.</param>
/// <param name="Destination">Destination address and port.</param>
/// <param name="Payload">The UDP payload (for NatNet: the whole NatNet packet, header included).</param>
/// <param name="BlockOffset">Byte offset in the file of the block that completed the datagram.</param>
public sealed record CapturedUdpDatagram(DateTimeOffset Timestamp, IPEndPoint Source, IPEndPoint Destination, ReadOnlyMemory<byte> Payload, long BlockOffset);
