namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// A smooth random signal: a sum of sinusoids with random frequencies in a band, random phases and
/// amplitudes, scaled to unit RMS. Infinitely differentiable, so joint angles built from it are smooth.
/// Immutable after construction.
/// </summary>
internal sealed class SmoothSignal
{
    private readonly double[] _omega;
    private readonly double[] _phase;
    private readonly double[] _amplitude;

    public SmoothSignal(Xoshiro256 rng, double minHz, double maxHz, int components = 3)
    {
        _omega = new double[components];
        _phase = new double[components];
        _amplitude = new double[components];
        var power = 0.0;
        for (var k = 0; k < components; k++)
        {
            _omega[k] = 2.0 * Math.PI * rng.Uniform(minHz, maxHz);
            _phase[k] = rng.Uniform(0, 2.0 * Math.PI);
            _amplitude[k] = rng.Uniform(0.5, 1.0);
            power += 0.5 * _amplitude[k] * _amplitude[k];
        }
        var scale = 1.0 / Math.Sqrt(power);
        for (var k = 0; k < components; k++)
        {
            _amplitude[k] *= scale;
        }
    }

    /// <summary>The value at time <paramref name="t"/> seconds (unit RMS over a long time).</summary>
    public double At(double t)
    {
        var v = 0.0;
        for (var k = 0; k < _omega.Length; k++)
        {
            v += _amplitude[k] * Math.Sin(_omega[k] * t + _phase[k]);
        }
        return v;
    }
}
