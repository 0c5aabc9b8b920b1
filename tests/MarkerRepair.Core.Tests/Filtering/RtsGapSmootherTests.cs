using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class RtsGapSmootherTests
{
    private static KalmanSettings Fixed(double r, double qa, double v0) =>
        new(r, qa, qa, 1.0, false, 0, double.PositiveInfinity, v0, 0);

    [Fact]
    public void Smooth_EqualsTheBatchPosteriorOfTheSameModel()
    {
        // The RTS smoother must give the exact posterior mean and variance of the linear-Gaussian model,
        // computed here in one piece with MathNet (information form over all 2N states).
        const int n = 30;
        const double rate = 50;
        const double dt = 1 / rate;
        const double r = 1e-6;
        const double qa = 4.0;
        const double v0 = 1.0;
        var rng = new Random(11);
        var z = new Vec3[n];
        for (var t = 0; t < n; t++)
        {
            var missing = t is >= 10 and < 20 || t == 25;
            z[t] = missing ? Vec3.Missing : new Vec3(0.3 * Math.Sin(t * 0.2) + 1e-3 * rng.NextDouble(), 1, 2);
        }
        var smoother = new RtsGapSmoother(n, rate, Fixed(r, qa, v0), 1000);
        var smoothed = new Vec3[n];
        var sd = new float[n];
        smoother.Smooth(z, smoothed, sd);

        // Joint prior of the stacked states: s_0 ~ N([z_0, 0], diag(r, v0)), s_{t+1} = A s_t + w_t with
        // w_t ~ N(0, Q) (Q is rank one, so the covariance form is used), then conditioning on the measurements.
        var m = Matrix<double>.Build;
        var step = AxisTransition.ConstantVelocity(dt, qa);
        var a = m.DenseOfArray(new[,] { { 1.0, dt }, { 0.0, 1.0 } });
        var q = m.DenseOfArray(new[,] { { step.Q00, step.Q01 }, { step.Q01, step.Q11 } });
        var sigma = m.Dense(2 * n, 2 * n);
        var mu = Vector<double>.Build.Dense(2 * n);
        mu[0] = z[0].X;
        sigma.SetSubMatrix(0, 0, m.DenseDiagonal(2, 2, i => i == 0 ? r : v0));
        for (var t = 1; t < n; t++)
        {
            mu.SetSubVector(2 * t, 2, a * mu.SubVector(2 * (t - 1), 2));
            for (var u = 0; u < t; u++)
            {
                var cross = a * sigma.SubMatrix(2 * (t - 1), 2, 2 * u, 2);
                sigma.SetSubMatrix(2 * t, 2 * u, cross);
                sigma.SetSubMatrix(2 * u, 2 * t, cross.Transpose());
            }
            sigma.SetSubMatrix(2 * t, 2 * t, a * sigma.SubMatrix(2 * (t - 1), 2, 2 * (t - 1), 2) * a.Transpose() + q);
        }
        var rows = new List<int>();
        for (var t = 1; t < n; t++)
        {
            if (z[t].IsValid)
            {
                rows.Add(t);
            }
        }
        var h = m.Dense(rows.Count, 2 * n);
        var y = Vector<double>.Build.Dense(rows.Count);
        for (var i = 0; i < rows.Count; i++)
        {
            h[i, 2 * rows[i]] = 1.0;
            y[i] = z[rows[i]].X;
        }
        var gain = sigma * h.Transpose() * (h * sigma * h.Transpose() + m.DenseIdentity(rows.Count) * r).Inverse();
        var mean = mu + gain * (y - h * mu);
        var cov = sigma - gain * h * sigma;
        for (var t = 0; t < n; t++)
        {
            Assert.Equal(mean[2 * t], smoothed[t].X, 1e-7);
            Assert.Equal(Math.Sqrt(cov[2 * t, 2 * t]), sd[t], 2e-6);
        }
        Assert.Equal(1.0, smoothed[15].Y, 1e-9);
    }

    [Fact]
    public void Smooth_LinearMotionGap_IsBridgedFromBothSides()
    {
        const int n = 200;
        var z = new Vec3[n];
        for (var t = 0; t < n; t++)
        {
            z[t] = t is >= 80 and < 140 ? Vec3.Missing : new Vec3(0.01 * t, 0, 0);
        }
        var smoother = new RtsGapSmoother(n, 100, Fixed(0.25e-6, 1.0, 1.0), 240);
        var smoothed = new Vec3[n];
        var sd = new float[n];
        smoother.Smooth(z, smoothed, sd);
        for (var t = 80; t < 140; t++)
        {
            Assert.Equal(0.01 * t, smoothed[t].X, 1e-4);
        }
        // Most uncertain in the middle of the gap, certain at its ends.
        Assert.True(sd[110] > sd[82] && sd[110] > sd[137]);
    }

    [Fact]
    public void Smooth_GapLongerThanHorizon_LeavesItsFarPartUnestimated()
    {
        const int n = 100;
        var z = new Vec3[n];
        for (var t = 0; t < n; t++)
        {
            z[t] = t is >= 20 and < 80 ? Vec3.Missing : new Vec3(0, 0, 0);
        }
        var smoother = new RtsGapSmoother(n, 100, Fixed(0.25e-6, 1.0, 1.0), 10);
        var smoothed = new Vec3[n];
        var sd = new float[n];
        smoother.Smooth(z, smoothed, sd);
        Assert.True(smoothed[29].IsValid);   // 10 frames after the last measurement (19)
        Assert.False(smoothed[30].IsValid);  // beyond the horizon
        Assert.True(float.IsNaN(sd[50]));
        Assert.True(smoothed[80].IsValid);   // a new segment starts
    }

    [Fact]
    public void InnovationNis_IsAboutThreeForMotionTheModelExpects_AndLargeWhereTheMotionOutrunsIt()
    {
        // 0.5 mm noise per axis (the model's own measurement variance), a marker at rest and then whipped round a
        // 0.3 m circle at 8 revolutions a second for half a second.
        const int n = 600;
        const double rate = 100;
        var rng = new Random(4);
        var z = new Vec3[n];
        for (var t = 0; t < n; t++)
        {
            var p = Vec3.Zero;
            if (t is >= 300 and < 350)
            {
                var a = 2 * Math.PI * 8 * (t - 300) / rate;
                p = new Vec3(0.3 * (Math.Cos(a) - 1), 0.3 * Math.Sin(a), 0);
            }
            z[t] = p + new Vec3(Gauss(rng), Gauss(rng), Gauss(rng)) * 0.0005;
        }
        var smoother = new RtsGapSmoother(n, rate, Fixed(0.25e-6, 1.0, 0.1), 240);
        smoother.Smooth(z, new Vec3[n], new float[n]);
        var nis = smoother.InnovationNis.ToArray();
        var calm = nis[100..280].Where(double.IsFinite).Average();
        var whipped = nis[305..350].Where(double.IsFinite).Average();
        Assert.InRange(calm, 1.5, 6.0);
        Assert.True(whipped > 10 * calm, $"calm {calm:F1}, whipped {whipped:F1}");
        Assert.True(double.IsNaN(nis[0]));   // no prediction before the first measurement
    }

    private static double Gauss(Random rng) =>
        Math.Sqrt(-2 * Math.Log(1 - rng.NextDouble())) * Math.Cos(2 * Math.PI * rng.NextDouble());
}
