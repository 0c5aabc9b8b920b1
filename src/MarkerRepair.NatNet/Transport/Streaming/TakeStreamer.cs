using System.Globalization;
using System.Net;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Transport.Streaming;

/// <summary>
/// Plays a <see cref="Take"/> through a <see cref="NatNetServer"/> at the take's native rate (times
/// <see cref="TakeStreamerOptions.Speed"/>), as Motive plays a take: model definitions from
/// <see cref="TakeFrameBuilder"/>, then one frame per period on a dedicated thread, optionally looping.
/// Each frame's three high-resolution stamps are the server clock at the frame's scheduled time (capture)
/// and at sending. "TimelineStop" and "TimelinePlay" requests pause and resume the playback when the
/// server's <see cref="NatNetServerOptions.RequestHandler"/> is <see cref="HandleRequest"/>.
/// <para>Usage: <c>var s = new TakeStreamer(take, o); var server = new NatNetServer(serverOptions with
/// { RequestHandler = s.HandleRequest }); server.Start(); s.Start(server); await s.Completion;</c></para>
/// </summary>
public sealed class TakeStreamer : IDisposable
{
    private readonly TakeStreamerOptions _options;
    private readonly TimeProvider _time;
    private readonly FrameOfData _frame = new();
    private readonly ManualResetEventSlim _stop = new(false);
    private readonly ManualResetEventSlim _running = new(true);
    private readonly TaskCompletionSource _completion = new(TaskCreationOptions.RunContinuationsAsynchronously);
    private NatNetServer? _server;
    private Thread? _thread;
    private long _framesSent;
    private long _framesNotSent;
    private int _loops;
    private bool _disposed;

    /// <summary>Prepares the model definitions and frame layout of <paramref name="take"/>.</summary>
    public TakeStreamer(Take take, TakeStreamerOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(take);
        _options = options ?? new TakeStreamerOptions();
        if (!(_options.Speed > 0) || !double.IsFinite(_options.Speed))
        {
            throw new ArgumentOutOfRangeException(nameof(options), _options.Speed, "Speed must be a positive number");
        }
        _time = _options.Time ?? TimeProvider.System;
        Builder = new TakeFrameBuilder(take, _options.Frames);
    }

    /// <summary>The layout (model definitions, marker ids).</summary>
    public TakeFrameBuilder Builder { get; }

    /// <summary>Completes when the take has been played (without <see cref="TakeStreamerOptions.Loop"/>), after
    /// <see cref="TakeStreamerOptions.MaxFrames"/>, or on <see cref="Dispose"/>.</summary>
    public Task Completion => _completion.Task;

    /// <summary>Frames sent so far.</summary>
    public long FramesSent => Interlocked.Read(ref _framesSent);

    /// <summary>Frames the server refused (too large for one datagram).</summary>
    public long FramesNotSent => Interlocked.Read(ref _framesNotSent);

    /// <summary>Completed passes through the take.</summary>
    public int Loops => Volatile.Read(ref _loops);

    /// <summary>True while paused by <see cref="Pause"/> or "TimelineStop".</summary>
    public bool IsPaused => !_running.IsSet;

    /// <summary>Sets the server's model definitions and frame rate and starts playing on a new thread.</summary>
    public void Start(NatNetServer server)
    {
        ArgumentNullException.ThrowIfNull(server);
        ObjectDisposedException.ThrowIf(_disposed, this);
        if (_thread is not null)
        {
            throw new InvalidOperationException("the streamer is already started");
        }
        _server = server;
        server.SetModelDefinitions(Builder.ModelDefinitions);
        server.FrameRateHz = (float)Builder.FrameRateHz;
        server.CurrentMode = 2;
        _thread = new Thread(Run) { IsBackground = true, Name = "NatNet take streamer" };
        _thread.Start();
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
            $"streaming {Builder.FrameCount} frames of {Builder.Take.MarkerCount} markers at {Builder.FrameRateHz:0.###} Hz x {_options.Speed:0.###}{(_options.Loop ? ", looping" : "")}{(Builder.RotatesZUpToYUp ? "; Z-up take rotated to Y-up" : "")}"));
    }

    /// <summary>Pauses the playback (frames stop; the server keeps answering).</summary>
    public void Pause() => _running.Reset();

    /// <summary>Resumes after <see cref="Pause"/>.</summary>
    public void Resume() => _running.Set();

    /// <summary>A <see cref="NatNetRequestHandler"/>: "TimelineStop" pauses, "TimelinePlay" resumes (both answer 0);
    /// anything else is left to the server.</summary>
    public ResponseMessage? HandleRequest(string command, IPEndPoint client)
    {
        ArgumentNullException.ThrowIfNull(command);
        if (string.Equals(command, "TimelineStop", StringComparison.OrdinalIgnoreCase))
        {
            Pause();
            return ResponseMessage.FromInt32(0);
        }
        if (string.Equals(command, "TimelinePlay", StringComparison.OrdinalIgnoreCase))
        {
            Resume();
            return ResponseMessage.FromInt32(0);
        }
        return null;
    }

    /// <summary>Stops the playback thread.</summary>
    public void Dispose()
    {
        if (_disposed)
        {
            return;
        }
        _disposed = true;
        _stop.Set();
        _running.Set();
        if (_thread is not null && _thread != Thread.CurrentThread)
        {
            _thread.Join(TimeSpan.FromSeconds(2));
        }
        _completion.TrySetResult();
        _stop.Dispose();
        _running.Dispose();
    }

    private void Run()
    {
        try
        {
            Play();
        }
        catch (Exception e) when (e is ObjectDisposedException)
        {
        }
        catch (Exception e)
        {
            Log(NatNetLogLevel.Error, "take streaming failed: " + e.Message);
            _completion.TrySetException(e);
            return;
        }
        _completion.TrySetResult();
    }

    private void Play()
    {
        var server = _server!;
        var frequency = _time.TimestampFrequency;
        var periodTicks = frequency / (Builder.FrameRateHz * _options.Speed);
        var firstFrame = Builder.Take.FirstFrame;
        var count = Builder.FrameCount;
        if (count == 0)
        {
            return;
        }
        var start = _time.GetTimestamp();
        long scheduled = 0;
        long sent = 0;
        var index = 0;
        var loop = 0;
        while (!_stop.IsSet)
        {
            if (!_running.IsSet)
            {
                _running.Wait();
                start = _time.GetTimestamp();
                scheduled = 0;
                continue;
            }
            var due = start + (long)(scheduled * periodTicks);
            if (!WaitUntil(due))
            {
                break;
            }
            var absolute = (long)loop * count + index;
            Builder.Fill(index, _frame, (int)(firstFrame + absolute), absolute / Builder.FrameRateHz);
            _frame.CameraMidExposureTimestamp = due;
            _frame.CameraDataReceivedTimestamp = due;
            _frame.TransmitTimestamp = _time.GetTimestamp();
            if (server.SendFrame(_frame).IsSuccess)
            {
                Interlocked.Increment(ref _framesSent);
            }
            else
            {
                Interlocked.Increment(ref _framesNotSent);
            }
            sent++;
            scheduled++;
            if (_options.MaxFrames is { } max && sent >= max)
            {
                break;
            }
            if (++index == count)
            {
                loop++;
                Volatile.Write(ref _loops, loop);
                if (!_options.Loop)
                {
                    break;
                }
                index = 0;
            }
            if (_time.GetTimestamp() - due > frequency)
            {
                // More than a second behind (a debugger, a stalled machine): restart the schedule instead of bursting.
                start = _time.GetTimestamp();
                scheduled = 0;
            }
        }
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture, $"take streaming ended after {sent} frames"));
    }

    /// <summary>Sleeps, then yields, until <paramref name="due"/>; false when stopped meanwhile.</summary>
    private bool WaitUntil(long due)
    {
        var frequency = _time.TimestampFrequency;
        while (true)
        {
            var remaining = due - _time.GetTimestamp();
            if (remaining <= 0)
            {
                return !_stop.IsSet;
            }
            var ms = remaining * 1000.0 / frequency;
            if (ms > 1.5)
            {
                if (_stop.Wait(TimeSpan.FromMilliseconds(ms - 1.0)))
                {
                    return false;
                }
            }
            else
            {
                Thread.Yield();
            }
        }
    }

    private void Log(NatNetLogLevel level, string message) => _options.Log?.Invoke(level, message);
}
