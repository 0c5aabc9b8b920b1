using System.Buffers.Binary;
using System.Diagnostics;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Relay;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// The receiving end of one benchmark path: a UDP socket on 127.0.0.1 read by a dedicated thread that
/// stamps every FRAMEOFDATA datagram with <see cref="Stopwatch.GetTimestamp"/> as it leaves the socket,
/// reads its frame number (the first int32 of the payload) and records the time since the sender stamped
/// that frame number in <c>sendTicks</c>. Frames numbered below <c>firstMeasured</c> (the warm-up) are not
/// counted. With a server to connect to, it plays a vendor client: CONNECT at start and KEEPALIVE every
/// second. Allocation-free per datagram.
/// </summary>
internal sealed class BenchReceiver : IDisposable
{
    private readonly Socket _socket;
    private readonly long[] _sendTicks;
    private readonly bool[] _seen;
    private readonly int _firstMeasured;
    private readonly SocketAddress? _server;
    private readonly byte[] _keepAlive;
    private readonly byte[] _connect;
    private readonly Thread _thread;
    private volatile bool _stopping;
    private long _received;
    private long _duplicates;
    private int _connected;

    public BenchReceiver(string name, long[] sendTicks, int firstMeasured, IPEndPoint? server)
    {
        _sendTicks = sendTicks;
        _seen = new bool[sendTicks.Length];
        _firstMeasured = firstMeasured;
        _socket = UdpSockets.Bind(new IPEndPoint(IPAddress.Loopback, 0), name + " socket", reuseAddress: false);
        _server = server?.Serialize();
        _keepAlive = EmptyMessage.KeepAlive.ToPacket(NatNetVersion.V4_1);
        _connect = new ConnectMessage(new NatNetSender("NatNetLib", new NatNetVersion(4, 1), new NatNetVersion(4, 1)), new NatNetConnectOptions(false, default))
            .ToPacket(NatNetVersion.V4_1);
        Latency = new LatencyHistogram(Stopwatch.Frequency);
        _thread = new Thread(Run) { IsBackground = true, Name = name };
    }

    /// <summary>Where datagrams for this receiver go.</summary>
    public IPEndPoint LocalEndPoint => (IPEndPoint)_socket.LocalEndPoint!;

    /// <summary>Sender-to-receiver latency of the measured frames, Stopwatch ticks.</summary>
    public LatencyHistogram Latency { get; }

    /// <summary>Distinct measured frames received.</summary>
    public long Received => Interlocked.Read(ref _received);

    /// <summary>Measured frames received more than once.</summary>
    public long Duplicates => Interlocked.Read(ref _duplicates);

    /// <summary>True once the server answered CONNECT with SERVERINFO (always true without a server).</summary>
    public bool Connected => _server is null || Volatile.Read(ref _connected) != 0;

    public void Start()
    {
        if (_server is not null)
        {
            _socket.SendTo(_connect, SocketFlags.None, _server);
        }
        _thread.Start();
    }

    public void Dispose()
    {
        _stopping = true;
        if (_thread.IsAlive)
        {
            _thread.Join(UdpSockets.ReceivePollInterval * 3);
        }
        _socket.Dispose();
    }

    private void Run()
    {
        var buffer = GC.AllocateUninitializedArray<byte>(65_536, pinned: true);
        var remote = new SocketAddress(AddressFamily.InterNetwork);
        var second = Stopwatch.Frequency;
        var lastKeepAlive = Stopwatch.GetTimestamp();
        while (!_stopping)
        {
            int n;
            try
            {
                n = _socket.ReceiveFrom(buffer, SocketFlags.None, remote);
            }
            catch (SocketException)
            {
                n = 0;
            }
            catch (ObjectDisposedException)
            {
                break;
            }
            var now = Stopwatch.GetTimestamp();
            if (n >= NatNetLimits.HeaderBytes + 4)
            {
                var id = (NatNetMessageId)BinaryPrimitives.ReadUInt16LittleEndian(buffer);
                if (id == NatNetMessageId.FrameOfData)
                {
                    OnFrame(BinaryPrimitives.ReadInt32LittleEndian(buffer.AsSpan(NatNetLimits.HeaderBytes)), now);
                }
                else if (id == NatNetMessageId.ServerInfo)
                {
                    Volatile.Write(ref _connected, 1);
                }
            }
            if (_server is not null && now - lastKeepAlive > second)
            {
                lastKeepAlive = now;
                try
                {
                    _socket.SendTo(_keepAlive, SocketFlags.None, _server);
                }
                catch (SocketException)
                {
                }
            }
        }
    }

    private void OnFrame(int frameNumber, long now)
    {
        if (frameNumber < _firstMeasured || frameNumber >= _sendTicks.Length)
        {
            return;
        }
        if (_seen[frameNumber])
        {
            Interlocked.Increment(ref _duplicates);
            return;
        }
        _seen[frameNumber] = true;
        var sent = Volatile.Read(ref _sendTicks[frameNumber]);
        if (sent != 0)
        {
            Latency.Record(now - sent);
        }
        Interlocked.Increment(ref _received);
    }
}
