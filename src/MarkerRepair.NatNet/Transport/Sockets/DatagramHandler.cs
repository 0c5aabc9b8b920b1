using System.Net;

namespace MarkerRepair.NatNet.Transport.Sockets;

/// <summary>Called on the receive thread for every datagram. The span and the address are reused
/// after the call returns: copy what must be kept.</summary>
/// <param name="datagram">The UDP payload.</param>
/// <param name="remote">The sender's address.</param>
/// <param name="receiveTimestamp">When the datagram was taken from the socket, in ticks of the owner's
/// <see cref="TimeProvider"/> (Stopwatch ticks with <see cref="TimeProvider.System"/>).</param>
internal delegate void DatagramHandler(ReadOnlySpan<byte> datagram, SocketAddress remote, long receiveTimestamp);
