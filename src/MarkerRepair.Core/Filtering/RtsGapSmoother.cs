using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Filtering;

/// <summary>
/// Offline smoothing of one marker's track: the same per-axis constant-velocity Kalman filter as the
/// session (same transitions, same piecewise-velocity pseudo-measurements) run forward over the accepted
/// measurements, then the Rauch-Tung-Striebel backward pass
/// <c>C_t = P_t A_{t+1}^T (P-_{t+1})^-1</c>, <c>x^s_t = x_t + C_t (x^s_{t+1} - x-_{t+1})</c>,
/// <c>P^s_t = P_t + C_t (P^s_{t+1} - P-_{t+1}) C_t^T</c>, so a gap is estimated from both of its sides.
/// A new segment starts wherever the forward filter would restart (first measurement, or one more than
/// <c>maxGapFrames</c> after the last); frames after a segment's horizon get no estimate.
/// Frames are consecutive at a constant rate (a take). Buffers are allocated once per instance (one
/// take) and reused for every marker and axis.
/// </summary>
internal sealed class RtsGapSmoother
{
    private readonly int _frames;
    private readonly double _dt;
    private readonly KalmanSettings _ks;
    private readonly int _maxGapFrames;
    private readonly AxisKalmanFilter[] _prior;
    private readonly AxisKalmanFilter[] _post;
    private readonly double[] _f01Into;
    private readonly double[] _f11Into;
    private readonly bool[] _segmentStart;
    private readonly bool[] _inSegment;
    private readonly double[] _variance;
    private readonly double[] _nis;
    private readonly PiecewiseVelocitySampler _sampler;
    private readonly AdaptiveAcceleration _acceleration;

    public RtsGapSmoother(int frames, double frameRateHz, KalmanSettings settings, int maxGapFrames)
    {
        _frames = frames;
        _dt = 1.0 / frameRateHz;
        _ks = settings;
        _maxGapFrames = maxGapFrames;
        _prior = new AxisKalmanFilter[frames];
        _post = new AxisKalmanFilter[frames];
        _f01Into = new double[frames];
        _f11Into = new double[frames];
        _segmentStart = new bool[frames];
        _inSegment = new bool[frames];
        _variance = new double[frames];
        _nis = new double[frames];
        _sampler = settings.CreateSampler(1, frameRateHz);
        _acceleration = settings.CreateAdaptiveAcceleration(1);
    }

    /// <summary>
    /// Smooths one marker. <paramref name="accepted"/> holds, per frame, the accepted measurement in metres
    /// or <see cref="Vec3.Missing"/>. Writes the smoothed position (metres) and per-axis standard deviation
    /// (metres) for every frame inside a segment, <see cref="Vec3.Missing"/> and NaN elsewhere.
    /// </summary>
    public void Smooth(ReadOnlySpan<Vec3> accepted, Span<Vec3> smoothed, Span<float> sdMetres)
    {
        if (accepted.Length != _frames || smoothed.Length != _frames || sdMetres.Length != _frames)
        {
            throw new ArgumentException("span lengths must equal the smoother's frame count");
        }
        Array.Clear(_variance);
        Array.Fill(_nis, double.NaN);
        for (var axis = 0; axis < 3; axis++)
        {
            Forward(accepted, axis);
            Backward(axis, smoothed);
        }
        for (var f = 0; f < _frames; f++)
        {
            if (_inSegment[f])
            {
                sdMetres[f] = (float)Math.Sqrt(_variance[f] / 3.0);
            }
            else
            {
                smoothed[f] = Vec3.Missing;
                sdMetres[f] = float.NaN;
            }
        }
    }

    private void Forward(ReadOnlySpan<Vec3> accepted, int axis)
    {
        var cv = AxisTransition.ConstantVelocity(_dt, 1.0);
        var filter = default(AxisKalmanFilter);
        var tracked = false;
        var updatedLast = false;
        var lastMeasured = 0;
        var meanVelocity = 0.0;
        var velocityVariance = 0.0;
        var meanWeight = _ks.MeanVelocityWeight(_dt);
        var spreadWeight = KalmanSettings.VelocitySpreadWeight(_dt);
        var releaseWeight = _acceleration.ReleaseWeight(_dt);
        var r = _ks.MeasurementVariance;
        _sampler.ClearAll();
        _acceleration.ResetAll();
        for (var f = 0; f < _frames; f++)
        {
            var z = accepted[f];
            var has = z.IsValid;
            var valid = false;
            _segmentStart[f] = false;
            if (tracked)
            {
                var step = updatedLast
                    ? cv.WithAccelerationVariance(_acceleration.Variance(0))
                    : AxisTransition.Coasting(_dt, (f - 1 - lastMeasured) * _dt, _ks.CoastTauSeconds, 1.0)
                        .WithAccelerationVariance(_acceleration.Variance(0))
                        .WithVelocityUncertainty(velocityVariance);
                _f01Into[f] = step.F01;
                _f11Into[f] = step.F11;
                filter.Predict(step, meanVelocity);
                // A measurement may close a gap of up to maxGapFrames missing frames.
                valid = f - lastMeasured <= (has ? _maxGapFrames + 1 : _maxGapFrames);
            }
            _prior[f] = filter;
            var t = f * _dt;
            if (has)
            {
                var zAxis = Component(z, axis);
                if (!tracked || !valid)
                {
                    filter.Initialize(zAxis, 0, r, 0, _ks.InitialVelocityVariance);
                    _segmentStart[f] = true;
                    _sampler.Clear(0);
                    _acceleration.Reset(0);
                }
                else
                {
                    if (updatedLast)
                    {
                        // One frame's prediction against the measurement: the squared innovation over its variance.
                        var innovation = zAxis - filter.X;
                        var nis = innovation * innovation / filter.InnovationVariance(r);
                        _nis[f] = axis == 0 ? nis : _nis[f] + nis;
                    }
                    if (_sampler.TryGetAcceleration(0, t, z, out var acc, out var spans))
                    {
                        _acceleration.Observe(0, acc, spans, releaseWeight);
                    }
                    if (_sampler.TryGetVelocity(0, t, z, out var zv, out var span))
                    {
                        _ks.VelocityNoise(span, _acceleration.Variance(0), out var rpv, out var rvv);
                        filter.UpdatePositionAndVelocity(zAxis, Component(zv, axis), r, rpv, rvv);
                    }
                    else
                    {
                        filter.UpdatePosition(zAxis, r);
                    }
                }
                _sampler.Push(0, t, z);
                meanVelocity += (filter.V - meanVelocity) * meanWeight;
                // Per axis here (the session averages its three axes): the velocity's spread about its mean.
                var spread = filter.V - meanVelocity;
                velocityVariance += (spread * spread - velocityVariance) * spreadWeight;
                tracked = true;
                valid = true;
                updatedLast = true;
                lastMeasured = f;
            }
            else
            {
                updatedLast = false;
                if (tracked && !valid)
                {
                    tracked = false;
                }
            }
            _post[f] = filter;
            _inSegment[f] = tracked && valid;
        }
    }

    /// <summary>Per frame of the last <see cref="Smooth"/>, the normalised innovation squared of the one-frame prediction,
    /// summed over the three axes (expected 3 when the model's covariance is right); NaN where there was none.</summary>
    public ReadOnlySpan<double> InnovationNis => _nis;

    private void Backward(int axis, Span<Vec3> smoothed)
    {
        var xs = 0.0;
        var vs = 0.0;
        var s00 = 0.0;
        var s01 = 0.0;
        var s11 = 0.0;
        for (var f = _frames - 1; f >= 0; f--)
        {
            if (!_inSegment[f])
            {
                continue;
            }
            var post = _post[f];
            if (f == _frames - 1 || !_inSegment[f + 1] || _segmentStart[f + 1])
            {
                xs = post.X;
                vs = post.V;
                s00 = post.P00;
                s01 = post.P01;
                s11 = post.P11;
            }
            else
            {
                var f01 = _f01Into[f + 1];
                var f11 = _f11Into[f + 1];
                var prior = _prior[f + 1];
                // P A^T
                var m00 = post.P00 + f01 * post.P01;
                var m01 = f11 * post.P01;
                var m10 = post.P01 + f01 * post.P11;
                var m11 = f11 * post.P11;
                // (P-)^-1
                var det = prior.P00 * prior.P11 - prior.P01 * prior.P01;
                var i00 = prior.P11 / det;
                var i01 = -prior.P01 / det;
                var i11 = prior.P00 / det;
                // C = P A^T (P-)^-1
                var c00 = m00 * i00 + m01 * i01;
                var c01 = m00 * i01 + m01 * i11;
                var c10 = m10 * i00 + m11 * i01;
                var c11 = m10 * i01 + m11 * i11;
                // x^s = x + C (x^s_{t+1} - x-_{t+1})
                var dx = xs - prior.X;
                var dv = vs - prior.V;
                xs = post.X + c00 * dx + c01 * dv;
                vs = post.V + c10 * dx + c11 * dv;
                // P^s = P + C (P^s_{t+1} - P-_{t+1}) C^T
                var d00 = s00 - prior.P00;
                var d01 = s01 - prior.P01;
                var d11 = s11 - prior.P11;
                var e00 = c00 * d00 + c01 * d01;
                var e01 = c00 * d01 + c01 * d11;
                var e10 = c10 * d00 + c11 * d01;
                var e11 = c10 * d01 + c11 * d11;
                s00 = post.P00 + e00 * c00 + e01 * c01;
                s01 = post.P01 + e00 * c10 + e01 * c11;
                s11 = post.P11 + e10 * c10 + e11 * c11;
            }
            smoothed[f] = SetComponent(axis == 0 ? Vec3.Zero : smoothed[f], axis, xs);
            _variance[f] += Math.Max(s00, 0);
        }
    }

    private static double Component(Vec3 v, int axis) => axis switch
    {
        0 => v.X,
        1 => v.Y,
        _ => v.Z,
    };

    private static Vec3 SetComponent(Vec3 v, int axis, double value) => axis switch
    {
        0 => v with { X = value },
        1 => v with { Y = value },
        _ => v with { Z = value },
    };
}
