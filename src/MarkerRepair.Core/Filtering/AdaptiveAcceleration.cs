namespace MarkerRepair.Core.Filtering;

/// <summary>
/// Per-marker process noise that follows the marker: the acceleration variance sigmaA^2 of each marker
/// is tracked from its sampled accelerations (<see cref="PiecewiseVelocitySampler.TryGetAcceleration"/>),
/// rising within a frame or two when the marker speeds up (attack) and relaxing over
/// <c>releaseSeconds</c> when it calms down, never below the floor. A pelvis marker then gets a tight
/// innovation gate (a 30 mm spike stands out), a wrist in a serve a wide one (its real accelerations pass),
/// and a gap's uncertainty grows at the marker's own pace. The noise of the estimate itself
/// (<c>6 r / T^4</c> per axis for sampled positions T apart) is subtracted. Preallocated; allocation-free.
/// </summary>
internal sealed class AdaptiveAcceleration
{
    private const double Attack = 0.5;

    private readonly double[] _variance;
    private readonly double _initial;
    private readonly double _floor;
    private readonly double _releaseSeconds;
    private readonly double _r;
    private readonly bool _enabled;

    /// <param name="markerCount">Number of markers.</param>
    /// <param name="initialVariance">sigmaA^2 of a new marker, m^2/s^4 (the fixed value when disabled).</param>
    /// <param name="floorVariance">Lowest sigmaA^2, m^2/s^4.</param>
    /// <param name="releaseSeconds">Time constant of the decrease, seconds.</param>
    /// <param name="measurementVariance">R, m^2.</param>
    /// <param name="enabled">False: every marker keeps <paramref name="initialVariance"/>.</param>
    public AdaptiveAcceleration(int markerCount, double initialVariance, double floorVariance, double releaseSeconds, double measurementVariance, bool enabled)
    {
        _variance = new double[markerCount];
        _initial = initialVariance;
        _floor = floorVariance;
        _releaseSeconds = releaseSeconds;
        _r = measurementVariance;
        _enabled = enabled;
        Array.Fill(_variance, initialVariance);
    }

    /// <summary>The marker's current sigmaA^2, m^2/s^4.</summary>
    public double Variance(int marker) => _variance[marker];

    /// <summary>Back to the initial value (a new or re-initialised marker).</summary>
    public void Reset(int marker) => _variance[marker] = _initial;

    /// <summary>Back to at least the initial value, keeping a larger one (a track restarted on a measurement of a marker
    /// still in view: its accelerations have not changed).</summary>
    public void ResetAtLeast(int marker)
    {
        if (_variance[marker] < _initial)
        {
            _variance[marker] = _initial;
        }
    }

    /// <summary>Every marker back to the initial value.</summary>
    public void ResetAll() => Array.Fill(_variance, _initial);

    /// <summary>The release weight for a step of <paramref name="dtSeconds"/> (compute once per frame).</summary>
    public double ReleaseWeight(double dtSeconds) => 1.0 - Math.Exp(-dtSeconds / _releaseSeconds);

    private double _lastSpanProduct = double.NaN;
    private double _noiseTerm;

    /// <summary>Takes a sampled acceleration (m/s^2, three axes) whose positions were about sqrt(<paramref name="spanProduct"/>)
    /// apart; <paramref name="releaseWeight"/> from <see cref="ReleaseWeight"/>.</summary>
    public void Observe(int marker, Geometry.Vec3 acceleration, double spanProduct, double releaseWeight)
    {
        if (!_enabled)
        {
            return;
        }
        if (spanProduct != _lastSpanProduct)
        {
            // The noise term depends on the sampling spans alone: the same every frame of a steady stream.
            _lastSpanProduct = spanProduct;
            _noiseTerm = 6.0 * _r / (spanProduct * spanProduct);
        }
        var sample = acceleration.LengthSquared * (1.0 / 3.0) - _noiseTerm;
        if (sample < _floor)
        {
            sample = _floor;
        }
        var v = _variance[marker];
        var alpha = sample > v ? Attack : releaseWeight;
        v += alpha * (sample - v);
        _variance[marker] = v < _floor ? _floor : v;
    }
}
