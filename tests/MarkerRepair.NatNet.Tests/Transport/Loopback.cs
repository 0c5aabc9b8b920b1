using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>Servers and clients on 127.0.0.1 with ports chosen by the OS, and a raw socket that plays a vendor client.</summary>
internal static class Loopback
{
    public static NatNetServer Server(NatNetStreamingMode mode = NatNetStreamingMode.Unicast, TimeSpan? clientTimeout = null,
        int commandPort = 0, int dataPort = 0, NatNetRequestHandler? handler = null, NatNetLogHandler? log = null, NatNetVersion? version = null,
        Action<NatNetServer>? beforeStart = null)
    {
        var server = new NatNetServer(new NatNetServerOptions
        {
            Address = IPAddress.Loopback,
            CommandPort = commandPort,
            DataPort = dataPort,
            Mode = mode,
            ClientTimeout = clientTimeout ?? TimeSpan.FromSeconds(10),
            RequestHandler = handler,
            Log = log,
            NatNetVersion = version,
        });
        beforeStart?.Invoke(server);
        server.Start();
        return server;
    }

    public static NatNetClientOptions ClientOptions(NatNetServer server) => new()
    {
        ServerAddress = IPAddress.Loopback,
        ServerCommandPort = server.CommandEndPoint.Port,
        LocalAddress = IPAddress.Loopback,
    };

    public static NatNetClient Client(NatNetServer server, Func<NatNetClientOptions, NatNetClientOptions>? configure = null)
    {
        var options = ClientOptions(server);
        return new NatNetClient(configure is null ? options : configure(options));
    }

    /// <summary>A plain UDP socket on 127.0.0.1 (a vendor-like single-socket client, or a flood source).</summary>
    public static Socket RawSocket()
    {
        var s = new Socket(AddressFamily.InterNetwork, SocketType.Dgram, ProtocolType.Udp);
        s.Bind(new IPEndPoint(IPAddress.Loopback, 0));
        s.ReceiveTimeout = 2000;
        return s;
    }

    /// <summary>Receives datagrams until one with <paramref name="id"/> arrives (or the socket times out); returns it and its source.</summary>
    public static (byte[] Packet, IPEndPoint From) Receive(Socket socket, NatNetMessageId id, TimeSpan timeout)
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var deadline = DateTime.UtcNow + timeout;
        while (DateTime.UtcNow < deadline)
        {
            EndPoint from = new IPEndPoint(IPAddress.Any, 0);
            int n;
            try
            {
                n = socket.ReceiveFrom(buffer, ref from);
            }
            catch (SocketException)
            {
                break;
            }
            if (NatNetPacket.Identify(buffer.AsSpan(0, n)) == id)
            {
                return (buffer.AsSpan(0, n).ToArray(), (IPEndPoint)from);
            }
        }
        throw new TimeoutException($"no {id} within {timeout.TotalSeconds} s");
    }

    public static void Send<TMessage>(Socket socket, TMessage message, IPEndPoint to, NatNetVersion? version = null)
        where TMessage : INatNetMessage =>
        socket.SendTo(message.ToPacket(version ?? NatNetVersion.V4_1), to);

    public static ConnectMessage VendorConnect(NatNetVersion? bitstream = null) =>
        new(new NatNetSender("NatNetLib", new NatNetVersion(4, 1), new NatNetVersion(4, 1)), new NatNetConnectOptions(false, bitstream ?? default));
}
