namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// What the synthetic subject does when: a sequence of bouts of walking (6 to 12 s), reaching with the
/// left, right or both arms while standing (4 to 8 s) and standing or turning on the spot (3 to 6 s),
/// starting with a walk. Levels (walking weight, reach weights, 0 to 1) blend between bouts over 1.5 s
/// with a quintic smoothstep, so they are twice continuously differentiable. Immutable.
/// </summary>
internal sealed class ActivitySchedule
{
    private const double HalfTransitionSeconds = 0.75;

    private readonly List<double> _starts = [];
    private readonly List<(double Walk, double ReachL, double ReachR)> _levels = [];

    public ActivitySchedule(Xoshiro256 rng, double seconds)
    {
        var t = 0.0;
        var walking = true;
        while (t < seconds + 20)
        {
            _starts.Add(t);
            if (walking)
            {
                _levels.Add((1, 0, 0));
                t += rng.Uniform(6, 12);
            }
            else if (rng.NextDouble() < 0.7)
            {
                var side = rng.NextInt(3);
                _levels.Add(side switch
                {
                    0 => (0, 0.9, 0),
                    1 => (0, 0, 0.9),
                    _ => (0, 0.8, 0.8),
                });
                t += rng.Uniform(4, 8);
            }
            else
            {
                _levels.Add((0, 0, 0));
                t += rng.Uniform(3, 6);
            }
            walking = !walking;
        }
    }

    /// <summary>The levels at time <paramref name="t"/> seconds.</summary>
    public (double Walk, double ReachL, double ReachR) At(double t)
    {
        var k = _starts.BinarySearch(t);
        if (k < 0)
        {
            k = ~k - 1;
        }
        k = Math.Clamp(k, 0, _starts.Count - 1);
        var current = _levels[k];
        // Blend towards the previous bout just after a boundary, towards the next just before one.
        if (k > 0 && t - _starts[k] < HalfTransitionSeconds)
        {
            return Blend(_levels[k - 1], current, (t - _starts[k] + HalfTransitionSeconds) / (2 * HalfTransitionSeconds));
        }
        if (k + 1 < _starts.Count && _starts[k + 1] - t < HalfTransitionSeconds)
        {
            return Blend(current, _levels[k + 1], (t - _starts[k + 1] + HalfTransitionSeconds) / (2 * HalfTransitionSeconds));
        }
        return current;
    }

    private static (double, double, double) Blend((double W, double L, double R) a, (double W, double L, double R) b, double x)
    {
        var c = Math.Clamp(x, 0, 1);
        var s = c * c * c * (c * (6 * c - 15) + 10);
        return (a.W + (b.W - a.W) * s, a.L + (b.L - a.L) * s, a.R + (b.R - a.R) * s);
    }
}
