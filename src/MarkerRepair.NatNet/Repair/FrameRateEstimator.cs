namespace MarkerRepair.NatNet.Repair;

/// <summary>
/// Infers a stream's frame rate from frame numbers and timestamps (seconds): over a run of at least
/// <see cref="SpanFrames"/> frame numbers with increasing timestamps and no step of more than
/// <see cref="MaxStepFrames"/> frames, rate = frame-number span / time span. A run is restarted when
/// time or frame numbers go backwards or jump. Streams without timestamps (before NatNet 2.6: always 0)
/// never give a rate; after <see cref="GiveUpFrames"/> frames the caller falls back to a default.
/// Allocation-free. Not thread-safe.
/// </summary>
internal sealed class FrameRateEstimator
{
    /// <summary>Frame-number span over which the rate is measured (float32 timestamps of NatNet 2.6 are coarse).</summary>
    public const int SpanFrames = 16;

    /// <summary>Largest step between consecutive frames still counted as one run (dropped frames are fine).</summary>
    public const int MaxStepFrames = 8;

    /// <summary>Frames after which <see cref="GaveUp"/> turns true when no rate was found.</summary>
    public const int GiveUpFrames = 240;

    /// <summary>Lowest and highest rate believed, Hz.</summary>
    public const double MinRateHz = 1, MaxRateHz = 20_000;

    private bool _running;
    private long _firstFrame;
    private double _firstTime;
    private long _lastFrame;
    private double _lastTime;
    private int _observed;

    /// <summary>Frames observed since the last <see cref="Reset"/>.</summary>
    public int Observed => _observed;

    /// <summary>True when <see cref="GiveUpFrames"/> frames gave no rate (no usable timestamps).</summary>
    public bool GaveUp => _observed >= GiveUpFrames;

    /// <summary>Starts over.</summary>
    public void Reset()
    {
        _running = false;
        _observed = 0;
    }

    /// <summary>Observes one frame; true (with the rate, Hz) once a run is long enough.</summary>
    public bool Observe(long frameNumber, double timestampSeconds, out double rateHz)
    {
        rateHz = double.NaN;
        _observed++;
        if (!double.IsFinite(timestampSeconds))
        {
            _running = false;
            return false;
        }
        var step = frameNumber - _lastFrame;
        if (!_running || step <= 0 || step > MaxStepFrames || !(timestampSeconds > _lastTime))
        {
            _running = true;
            _firstFrame = _lastFrame = frameNumber;
            _firstTime = _lastTime = timestampSeconds;
            return false;
        }
        _lastFrame = frameNumber;
        _lastTime = timestampSeconds;
        if (frameNumber - _firstFrame < SpanFrames)
        {
            return false;
        }
        var rate = (frameNumber - _firstFrame) / (timestampSeconds - _firstTime);
        if (rate is < MinRateHz or > MaxRateHz || !double.IsFinite(rate))
        {
            _running = false;
            return false;
        }
        rateHz = rate;
        return true;
    }
}
