namespace MarkerRepair.NatNet.Transport.Streaming;

/// <summary>How a <see cref="TakeStreamer"/> plays a take.</summary>
public sealed record TakeStreamerOptions
{
    /// <summary>Start again at the first frame after the last (<c>--loop</c>); frame numbers keep increasing.</summary>
    public bool Loop { get; init; }

    /// <summary>Playback speed (<c>--speed</c>): 1 is the take's native rate, 2 twice as fast. Must be positive.</summary>
    public double Speed { get; init; } = 1.0;

    /// <summary>The frame layout (marker sets, ids, axes, marker size).</summary>
    public TakeFrameBuilderOptions Frames { get; init; } = new();

    /// <summary>Stop after this many frames (null: the take's length, or forever with <see cref="Loop"/>).</summary>
    public long? MaxFrames { get; init; }

    /// <summary>Log messages (start, loop, end).</summary>
    public NatNetLogHandler? Log { get; init; }

    /// <summary>Clock for pacing and frame stamps; null: <see cref="TimeProvider.System"/>. It must advance by itself (pacing sleeps on it).</summary>
    public TimeProvider? Time { get; init; }
}
