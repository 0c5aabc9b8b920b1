using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.NatNet.Transport.Sockets;

/// <summary>
/// A dedicated thread that receives datagrams from one socket into one reused buffer and hands each
/// to a handler synchronously. Allocation-free per datagram. Exceptions from the handler are
/// reported to <c>onHandlerError</c> and never end the loop; the loop ends on <see cref="Dispose"/>.
/// </summary>
internal sealed class DatagramReceiver : IDisposable
{
    private readonly Socket _socket;
    private readonly TimeProvider _time;
    private readonly DatagramHandler _handler;
    private readonly Action<Exception>? _onHandlerError;
    private readonly Thread _thread;
    private volatile bool _stopping;

    public DatagramReceiver(Socket socket, string threadName, TimeProvider time, DatagramHandler handler, Action<Exception>? onHandlerError)
    {
        _socket = socket;
        _time = time;
        _handler = handler;
        _onHandlerError = onHandlerError;
        _thread = new Thread(Run) { IsBackground = true, Name = threadName };
    }

    /// <summary>Datagrams received (including those the handler rejected).</summary>
    public long Received => Interlocked.Read(ref _received);

    private long _received;

    /// <summary>Socket errors that were not timeouts (logged by count only; the loop carries on).</summary>
    public long SocketErrors => Interlocked.Read(ref _socketErrors);

    private long _socketErrors;

    public void Start() => _thread.Start();

    public void Dispose()
    {
        _stopping = true;
        if (_thread.IsAlive && Thread.CurrentThread != _thread)
        {
            _thread.Join(UdpSockets.ReceivePollInterval * 3);
        }
    }

    private void Run()
    {
        var buffer = GC.AllocateUninitializedArray<byte>(65_536, pinned: true);
        var remote = new SocketAddress(_socket.AddressFamily);
        while (!_stopping)
        {
            int n;
            try
            {
                n = _socket.ReceiveFrom(buffer, SocketFlags.None, remote);
            }
            catch (SocketException e) when (e.SocketErrorCode is SocketError.TimedOut or SocketError.WouldBlock)
            {
                continue;
            }
            catch (SocketException e) when (e.SocketErrorCode is SocketError.ConnectionReset or SocketError.MessageSize)
            {
                Interlocked.Increment(ref _socketErrors);
                continue;
            }
            catch (SocketException)
            {
                if (_stopping)
                {
                    break;
                }
                Interlocked.Increment(ref _socketErrors);
                Thread.Sleep(10);
                continue;
            }
            catch (ObjectDisposedException)
            {
                break;
            }
            var timestamp = _time.GetTimestamp();
            Interlocked.Increment(ref _received);
            try
            {
                _handler(buffer.AsSpan(0, n), remote, timestamp);
            }
            catch (Exception e)
            {
                _onHandlerError?.Invoke(e);
            }
        }
    }
}
