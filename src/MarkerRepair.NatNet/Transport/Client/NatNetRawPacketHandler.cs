namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// Receives every datagram that came from the server, before decoding (for raw recording). Called on the
/// receive thread; the span is reused after the call.
/// </summary>
/// <param name="packet">The UDP payload.</param>
/// <param name="receiveTimestamp">When it was received, ticks of the client's <see cref="TimeProvider"/>.</param>
public delegate void NatNetRawPacketHandler(ReadOnlySpan<byte> packet, long receiveTimestamp);
