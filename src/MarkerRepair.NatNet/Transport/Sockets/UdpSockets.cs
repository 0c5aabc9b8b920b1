using System.Globalization;
using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.NatNet.Transport.Sockets;

/// <summary>
/// Creates the UDP sockets of the client and server, mapping the errors a user can fix (port in
/// use, address not local) to <see cref="NatNetBindException"/>.
/// </summary>
internal static class UdpSockets
{
    /// <summary>Receive and send buffer asked of the OS (it may grant less).</summary>
    public const int SocketBufferBytes = 4 * 1024 * 1024;

    /// <summary>The largest UDP payload over IPv4 (65,535 - 8 UDP - 20 IP header bytes).</summary>
    public const int MaxDatagramBytes = 65_507;

    /// <summary>How long a blocking receive waits before the loop checks whether it should stop.</summary>
    public static readonly TimeSpan ReceivePollInterval = TimeSpan.FromMilliseconds(200);

    /// <summary>Creates a UDP socket bound to <paramref name="endPoint"/>.</summary>
    /// <param name="endPoint">Local address and port (port 0: the OS chooses).</param>
    /// <param name="purpose">Named in error messages, e.g. "server command socket".</param>
    /// <param name="reuseAddress">Allow other sockets on the same port (multicast listeners).</param>
    public static Socket Bind(IPEndPoint endPoint, string purpose, bool reuseAddress)
    {
        var socket = new Socket(endPoint.AddressFamily, SocketType.Dgram, ProtocolType.Udp);
        try
        {
            if (reuseAddress)
            {
                socket.SetSocketOption(SocketOptionLevel.Socket, SocketOptionName.ReuseAddress, true);
            }
            TrySetBuffers(socket);
            DisableConnectionReset(socket);
            socket.ReceiveTimeout = (int)ReceivePollInterval.TotalMilliseconds;
            socket.Bind(endPoint);
            if (socket.AddressFamily == AddressFamily.InterNetwork)
            {
                socket.EnableBroadcast = true;
            }
            return socket;
        }
        catch (SocketException e)
        {
            socket.Dispose();
            throw ToBindException(e, endPoint, purpose);
        }
    }

    /// <summary>Joins <paramref name="group"/> on the interface that has <paramref name="localInterface"/>
    /// (<see cref="IPAddress.Any"/>: the OS default interface).</summary>
    public static void JoinMulticast(Socket socket, IPAddress group, IPAddress localInterface, string purpose)
    {
        try
        {
            socket.SetSocketOption(SocketOptionLevel.IP, SocketOptionName.AddMembership, new MulticastOption(group, localInterface));
            OnlyJoinedGroups(socket);
        }
        catch (SocketException e)
        {
            throw new NatNetBindException(
                string.Create(CultureInfo.InvariantCulture, $"{purpose}: cannot join multicast group {group} on interface {localInterface}: {e.Message}"),
                new IPEndPoint(localInterface, 0), NatNetBindFailure.MulticastJoinFailed, e);
        }
    }

    /// <summary>
    /// Linux: turns IP_MULTICAST_ALL off, so the socket receives only the groups it joined itself, not every group
    /// some other socket on the machine joined on the same port (a relay must not hear its own downstream group).
    /// Elsewhere this is already the behaviour.
    /// </summary>
    public static void OnlyJoinedGroups(Socket socket)
    {
        if (!OperatingSystem.IsLinux())
        {
            return;
        }
        try
        {
            Span<byte> off = stackalloc byte[4];
            socket.SetRawSocketOption(0, 49, off);
        }
        catch (SocketException)
        {
            // Kernels before 2.6.31 lack the option; nothing to do.
        }
    }

    /// <summary>Sets the interface and TTL used to send to multicast groups, and keeps local delivery on.</summary>
    public static void ConfigureMulticastSender(Socket socket, IPAddress? localInterface, int timeToLive, string purpose)
    {
        try
        {
            if (localInterface is not null && !localInterface.Equals(IPAddress.Any))
            {
                socket.SetSocketOption(SocketOptionLevel.IP, SocketOptionName.MulticastInterface, localInterface.GetAddressBytes());
            }
            socket.SetSocketOption(SocketOptionLevel.IP, SocketOptionName.MulticastTimeToLive, timeToLive);
            socket.SetSocketOption(SocketOptionLevel.IP, SocketOptionName.MulticastLoopback, true);
        }
        catch (SocketException e)
        {
            throw new NatNetBindException(
                string.Create(CultureInfo.InvariantCulture, $"{purpose}: cannot send multicast from interface {localInterface}: {e.Message}"),
                new IPEndPoint(localInterface ?? IPAddress.Any, 0), NatNetBindFailure.MulticastJoinFailed, e);
        }
    }

    /// <summary>The exit-worthy exception for a failed bind, with a message a user can act on.</summary>
    public static NatNetBindException ToBindException(SocketException e, IPEndPoint endPoint, string purpose)
    {
        var failure = e.SocketErrorCode switch
        {
            SocketError.AddressAlreadyInUse => NatNetBindFailure.PortInUse,
            SocketError.AddressNotAvailable => NatNetBindFailure.AddressNotLocal,
            SocketError.AccessDenied => NatNetBindFailure.AccessDenied,
            _ => NatNetBindFailure.Other,
        };
        var what = failure switch
        {
            NatNetBindFailure.PortInUse => string.Create(CultureInfo.InvariantCulture, $"port {endPoint.Port} is already in use on {endPoint.Address}"),
            NatNetBindFailure.AddressNotLocal => string.Create(CultureInfo.InvariantCulture, $"address {endPoint.Address} is not an address of this machine"),
            NatNetBindFailure.AccessDenied => string.Create(CultureInfo.InvariantCulture, $"access to {endPoint} was denied"),
            _ => e.Message,
        };
        return new NatNetBindException(
            string.Create(CultureInfo.InvariantCulture, $"{purpose}: cannot bind {endPoint}: {what}"), endPoint, failure, e);
    }

    /// <summary>A copy of a socket address (ReceiveFrom reuses its argument).</summary>
    public static SocketAddress Copy(SocketAddress address)
    {
        var copy = new SocketAddress(address.Family, address.Size);
        address.Buffer.Span[..address.Size].CopyTo(copy.Buffer.Span);
        return copy;
    }

    /// <summary>The socket address of an endpoint (allocates; not for the hot path).</summary>
    public static SocketAddress ToSocketAddress(IPEndPoint endPoint) => endPoint.Serialize();

    /// <summary>The endpoint of a socket address (allocates; not for the hot path).</summary>
    public static IPEndPoint ToEndPoint(SocketAddress address)
    {
        var template = address.Family == AddressFamily.InterNetworkV6 ? new IPEndPoint(IPAddress.IPv6Any, 0) : new IPEndPoint(IPAddress.Any, 0);
        return (IPEndPoint)template.Create(address);
    }

    private static void TrySetBuffers(Socket socket)
    {
        try
        {
            socket.ReceiveBufferSize = SocketBufferBytes;
            socket.SendBufferSize = SocketBufferBytes;
        }
        catch (SocketException)
        {
            // The OS keeps its defaults; not fatal.
        }
    }

    private static void DisableConnectionReset(Socket socket)
    {
        if (!OperatingSystem.IsWindows())
        {
            return;
        }
        // SIO_UDP_CONNRESET: without this, an ICMP port-unreachable for an earlier send makes the next
        // ReceiveFrom on Windows fail with ConnectionReset.
        const int SioUdpConnReset = unchecked((int)0x9800000C);
        try
        {
            socket.IOControl(SioUdpConnReset, [0, 0, 0, 0], null);
        }
        catch (SocketException)
        {
        }
    }
}
