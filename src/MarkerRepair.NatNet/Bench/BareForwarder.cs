using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// The benchmark's reference path: the least a relay can do. One UDP socket on 127.0.0.1, one thread,
/// a blocking receive and a send of the same bytes, unchanged, to <c>target</c>. Sockets made like the
/// relay's (same buffers and receive timeout), so the comparison is of the work in between.
/// </summary>
internal sealed class BareForwarder : IDisposable
{
    private readonly Socket _socket;
    private readonly SocketAddress _target;
    private readonly Thread _thread;
    private volatile bool _stopping;
    private long _forwarded;

    public BareForwarder(IPEndPoint target)
    {
        ArgumentNullException.ThrowIfNull(target);
        _target = target.Serialize();
        _socket = UdpSockets.Bind(new IPEndPoint(IPAddress.Loopback, 0), "bare forwarder socket", reuseAddress: false);
        _thread = new Thread(Run) { IsBackground = true, Name = "bare forwarder" };
    }

    /// <summary>Where datagrams to forward go.</summary>
    public IPEndPoint LocalEndPoint => (IPEndPoint)_socket.LocalEndPoint!;

    /// <summary>Datagrams forwarded.</summary>
    public long Forwarded => Interlocked.Read(ref _forwarded);

    public void Start() => _thread.Start();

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
        while (!_stopping)
        {
            try
            {
                var n = _socket.ReceiveFrom(buffer, SocketFlags.None, remote);
                _socket.SendTo(buffer.AsSpan(0, n), SocketFlags.None, _target);
                Interlocked.Increment(ref _forwarded);
            }
            catch (SocketException)
            {
            }
            catch (ObjectDisposedException)
            {
                break;
            }
        }
    }
}
