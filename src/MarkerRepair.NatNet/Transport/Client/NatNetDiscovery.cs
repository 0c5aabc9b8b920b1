using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// Finds NatNet servers: sends NAT_DISCOVERY from one socket to each target (by default the limited
/// broadcast address on port 1510) and collects the SERVERINFO answers until the timeout. Targets may
/// also be unicast addresses (e.g. 127.0.0.1 and a test server's port).
/// </summary>
public static class NatNetDiscovery
{
    /// <summary>Broadcasts to 255.255.255.255:1510 and returns every server that answered within <paramref name="timeout"/>.</summary>
    public static Task<IReadOnlyList<DiscoveredServer>> DiscoverAsync(TimeSpan timeout, IPAddress? localAddress = null, CancellationToken cancellationToken = default) =>
        DiscoverAsync([new IPEndPoint(IPAddress.Broadcast, 1510)], timeout, localAddress, cancellationToken);

    /// <summary>Sends NAT_DISCOVERY to each of <paramref name="targets"/> and returns the distinct servers that answered within <paramref name="timeout"/>.</summary>
    /// <param name="targets">Broadcast or unicast command endpoints.</param>
    /// <param name="timeout">How long to collect answers.</param>
    /// <param name="localAddress">Local address to send from (null: any).</param>
    /// <param name="cancellationToken">Stops early.</param>
    public static async Task<IReadOnlyList<DiscoveredServer>> DiscoverAsync(IReadOnlyList<IPEndPoint> targets, TimeSpan timeout, IPAddress? localAddress = null, CancellationToken cancellationToken = default)
    {
        ArgumentNullException.ThrowIfNull(targets);
        using var socket = UdpSockets.Bind(new IPEndPoint(localAddress ?? IPAddress.Any, 0), "NatNet discovery socket", reuseAddress: false);
        var request = new DiscoveryMessage(new NatNetSender("MarkerRepair", new NatNetVersion(0, 1), NatNetVersion.Latest)).ToPacket(NatNetVersion.Latest);
        foreach (var target in targets)
        {
            try
            {
                await socket.SendToAsync(request, SocketFlags.None, target, cancellationToken).ConfigureAwait(false);
            }
            catch (SocketException)
            {
                // An unreachable target (no broadcast route) is simply not answered.
            }
        }
        var found = new List<DiscoveredServer>();
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        using var window = CancellationTokenSource.CreateLinkedTokenSource(cancellationToken);
        window.CancelAfter(timeout);
        while (!window.IsCancellationRequested)
        {
            SocketReceiveFromResult received;
            try
            {
                received = await socket.ReceiveFromAsync(buffer, SocketFlags.None, new IPEndPoint(IPAddress.Any, 0), window.Token).ConfigureAwait(false);
            }
            catch (OperationCanceledException)
            {
                break;
            }
            catch (SocketException)
            {
                continue;
            }
            var datagram = buffer.AsSpan(0, received.ReceivedBytes);
            if (!NatNetPacket.TryRead(datagram, out var packet).IsSuccess || packet.MessageId != NatNetMessageId.ServerInfo)
            {
                continue;
            }
            if (!ServerInfoMessage.TryRead(packet.Payload, default, out var info, out _).IsSuccess)
            {
                continue;
            }
            var from = (IPEndPoint)received.RemoteEndPoint;
            if (!found.Exists(s => s.EndPoint.Equals(from)))
            {
                found.Add(new DiscoveredServer(from, info));
            }
        }
        cancellationToken.ThrowIfCancellationRequested();
        return found;
    }
}
