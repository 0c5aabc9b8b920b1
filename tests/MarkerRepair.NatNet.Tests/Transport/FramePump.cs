using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>Sends <see cref="TestFrames"/> through a server at a fixed rate on its own thread until disposed.</summary>
internal sealed class FramePump : IDisposable
{
    private readonly Thread _thread;
    private volatile bool _stop;
    private volatile NatNetServer _server;
    private int _next;

    public FramePump(NatNetServer server, double rateHz = 200, int markers = 3)
    {
        _server = server;
        _thread = new Thread(() =>
        {
            var frame = new FrameOfData();
            var period = TimeSpan.FromSeconds(1 / rateHz);
            while (!_stop)
            {
                var n = Interlocked.Increment(ref _next);
                TestFrames.Fill(frame, n, markers);
                frame.CameraMidExposureTimestamp = System.Diagnostics.Stopwatch.GetTimestamp() - System.Diagnostics.Stopwatch.Frequency / 200;
                _server.SendFrame(frame);
                Thread.Sleep(period);
            }
        }) { IsBackground = true, Name = "test frame pump" };
        _thread.Start();
    }

    /// <summary>The last frame number sent.</summary>
    public int Sent => Volatile.Read(ref _next);

    /// <summary>Sends through another server from now on (a restarted one).</summary>
    public void Retarget(NatNetServer server) => _server = server;

    public void Dispose()
    {
        _stop = true;
        _thread.Join(TimeSpan.FromSeconds(2));
    }
}
