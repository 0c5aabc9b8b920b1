using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Filtering;

/// <summary>
/// Measures the filter's R and Q on a clean take, for the defaults of <c>RepairOptions</c> (not per frame).
/// <list type="bullet">
/// <item>Measurement noise: the fourth difference
/// <c>x_{t+2} - 4 x_{t+1} + 6 x_t - 4 x_{t-1} + x_{t-2}</c> of white noise of variance r has variance 70 r,
/// while smooth motion contributes only its fourth derivative times dt^4. The median of its square is used
/// (robust to the few fast frames): <c>r = median(d4^2) / (70 * 0.4549)</c>, 0.4549 being the median of
/// a chi-square with one degree of freedom.</item>
/// <item>Acceleration: the second difference <c>x_{t+1} - 2 x_t + x_{t-1}</c> is <c>a dt^2</c> plus noise of
/// variance 6 r, so <c>sigmaA^2 = (mean(d2^2) - 6 r) / dt^4</c>: the r.m.s. acceleration the
/// constant-velocity model must absorb each frame, per axis.</item>
/// </list>
/// Only runs of consecutive measured samples are used. Positions in metres in, millimetres out.
/// </summary>
public static class KalmanNoiseEstimator
{
    private const double MedianChiSquare1 = 0.454936423119572;

    /// <summary>Estimates the noise of every marker of <paramref name="take"/> together.</summary>
    /// <exception cref="ArgumentException">The take has too few consecutive measured samples.</exception>
    public static NoiseEstimate Estimate(Take take)
    {
        ArgumentNullException.ThrowIfNull(take);
        var dt = 1.0 / take.FrameRateHz;
        var d4Squares = new List<double>();
        var accelerations = new List<double>();
        double d2SumSquares = 0;
        long d2Count = 0;
        var n = take.MarkerCount;
        for (var m = 0; m < n; m++)
        {
            for (var f = 2; f + 2 < take.FrameCount; f++)
            {
                var a = take.Get(f - 2, m);
                var b = take.Get(f - 1, m);
                var c = take.Get(f, m);
                var d = take.Get(f + 1, m);
                var e = take.Get(f + 2, m);
                if (b.IsValid && c.IsValid && d.IsValid)
                {
                    var d2 = d - 2.0 * c + b;
                    d2SumSquares += d2.LengthSquared;
                    d2Count += 3;
                    accelerations.Add(Math.Abs(d2.X) / (dt * dt));
                    accelerations.Add(Math.Abs(d2.Y) / (dt * dt));
                    accelerations.Add(Math.Abs(d2.Z) / (dt * dt));
                    if (a.IsValid && e.IsValid)
                    {
                        var d4 = e - 4.0 * d + 6.0 * c - 4.0 * b + a;
                        d4Squares.Add(d4.X * d4.X);
                        d4Squares.Add(d4.Y * d4.Y);
                        d4Squares.Add(d4.Z * d4.Z);
                    }
                }
            }
        }
        if (d4Squares.Count < 30)
        {
            throw new ArgumentException("the take has too few runs of five consecutive measured samples to estimate noise", nameof(take));
        }
        d4Squares.Sort();
        accelerations.Sort();
        var r = Median(d4Squares) / (70.0 * MedianChiSquare1);
        var sigmaA2 = Math.Max(d2SumSquares / d2Count - 6.0 * r, 0) / (dt * dt * dt * dt);
        var p99 = accelerations[(int)Math.Min(accelerations.Count - 1, Math.Round(0.99 * (accelerations.Count - 1)))];
        return new NoiseEstimate(Math.Sqrt(r) * 1e3, Math.Sqrt(sigmaA2) * 1e3, p99 * 1e3, d2Count);
    }

    private static double Median(List<double> sorted)
    {
        var c = sorted.Count;
        return c % 2 == 1 ? sorted[c / 2] : 0.5 * (sorted[c / 2 - 1] + sorted[c / 2]);
    }
}
