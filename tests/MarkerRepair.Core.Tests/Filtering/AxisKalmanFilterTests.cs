using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class AxisKalmanFilterTests
{
    private const double Tol = 1e-12;

    [Fact]
    public void Predict_HandComputedCase_MatchesEquations4And5()
    {
        // x = 1 m, v = 2 m/s, P = [[0.5, 0.1], [0.1, 0.2]], dt = 0.1 s, sigmaA^2 = 4 m^2/s^4.
        // Q = 4 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]] = [[1e-4, 2e-3], [2e-3, 0.04]].
        var f = new AxisKalmanFilter();
        f.Initialize(1.0, 2.0, 0.5, 0.1, 0.2);
        f.Predict(AxisTransition.ConstantVelocity(0.1, 4.0));
        Assert.Equal(1.2, f.X, Tol);
        Assert.Equal(2.0, f.V, Tol);
        Assert.Equal(0.5 + 0.02 + 0.002 + 1e-4, f.P00, Tol);
        Assert.Equal(0.1 + 0.02 + 2e-3, f.P01, Tol);
        Assert.Equal(0.2 + 0.04, f.P11, Tol);
    }

    [Fact]
    public void UpdatePosition_HandComputedCase_MatchesEquations6To8()
    {
        var f = new AxisKalmanFilter();
        f.Initialize(1.2, 2.0, 0.5221, 0.122, 0.24);
        f.UpdatePosition(1.5, 0.1);
        // S = 0.6221, K = [0.5221, 0.122] / S, y = 0.3.
        Assert.Equal(1.4517762417617748, f.X, Tol);
        Assert.Equal(2.058832985050635, f.V, Tol);
        Assert.Equal(0.08392541392059151, f.P00, Tol);
        Assert.Equal(0.01961099501687831, f.P01, Tol);
        Assert.Equal(0.21607458607940846, f.P11, Tol);
    }

    [Fact]
    public void PredictAndUpdate_RandomCases_MatchMathNetMatrixAlgebra()
    {
        var rng = new Random(42);
        var m = Matrix<double>.Build;
        for (var trial = 0; trial < 200; trial++)
        {
            var p00 = 0.01 + rng.NextDouble();
            var p11 = 0.01 + rng.NextDouble();
            var p01 = (rng.NextDouble() * 2 - 1) * 0.9 * Math.Sqrt(p00 * p11);
            var x = rng.NextDouble() * 2 - 1;
            var v = rng.NextDouble() * 2 - 1;
            var dt = 0.001 + rng.NextDouble() * 0.05;
            var qa = rng.NextDouble() * 100;
            var z = rng.NextDouble() * 2 - 1;
            var r = 1e-6 + rng.NextDouble() * 0.01;

            var f = new AxisKalmanFilter();
            f.Initialize(x, v, p00, p01, p11);
            var step = trial % 2 == 0
                ? AxisTransition.ConstantVelocity(dt, qa)
                : AxisTransition.Coasting(dt, rng.NextDouble() * 0.3, 0.15, qa);
            var u = rng.NextDouble() - 0.5;
            f.Predict(step, u);
            f.UpdatePosition(z, r);

            var a = m.DenseOfArray(new[,] { { 1.0, step.F01 }, { 0.0, step.F11 } });
            var b = Vector<double>.Build.Dense([step.B0, step.B1]);
            var q = m.DenseOfArray(new[,] { { step.Q00, step.Q01 }, { step.Q01, step.Q11 } });
            var p = m.DenseOfArray(new[,] { { p00, p01 }, { p01, p11 } });
            var s = Vector<double>.Build.Dense([x, v]);
            var h = m.DenseOfArray(new[,] { { 1.0, 0.0 } });
            var sPred = a * s + b * u;
            var pPred = a * p * a.Transpose() + q;
            var k = pPred * h.Transpose() * (h * pPred * h.Transpose() + m.DenseOfArray(new[,] { { r } })).Inverse();
            var sNew = sPred + k * (Vector<double>.Build.Dense([z]) - h * sPred);
            var pNew = (m.DenseIdentity(2) - k * h) * pPred;

            Assert.Equal(sNew[0], f.X, 1e-9);
            Assert.Equal(sNew[1], f.V, 1e-9);
            Assert.Equal(pNew[0, 0], f.P00, 1e-9);
            Assert.Equal(pNew[0, 1], f.P01, 1e-9);
            Assert.Equal(pNew[1, 1], f.P11, 1e-9);
        }
    }

    [Fact]
    public void UpdatePositionAndVelocity_RandomCases_MatchMathNetWithCorrelatedR()
    {
        var rng = new Random(7);
        var m = Matrix<double>.Build;
        for (var trial = 0; trial < 200; trial++)
        {
            var p00 = 0.01 + rng.NextDouble();
            var p11 = 0.01 + rng.NextDouble();
            var p01 = (rng.NextDouble() * 2 - 1) * 0.9 * Math.Sqrt(p00 * p11);
            var r = 0.001 + rng.NextDouble() * 0.1;
            var rvv = 0.01 + rng.NextDouble();
            var rpv = (rng.NextDouble() * 2 - 1) * 0.9 * Math.Sqrt(r * rvv);
            var (x, v, z, zv) = (rng.NextDouble(), rng.NextDouble(), rng.NextDouble(), rng.NextDouble());

            var f = new AxisKalmanFilter();
            f.Initialize(x, v, p00, p01, p11);
            f.UpdatePositionAndVelocity(z, zv, r, rpv, rvv);

            var p = m.DenseOfArray(new[,] { { p00, p01 }, { p01, p11 } });
            var rr = m.DenseOfArray(new[,] { { r, rpv }, { rpv, rvv } });
            var k = p * (p + rr).Inverse();
            var s = Vector<double>.Build.Dense([x, v]) + k * Vector<double>.Build.Dense([z - x, zv - v]);
            var pNew = (m.DenseIdentity(2) - k) * p;

            Assert.Equal(s[0], f.X, 1e-9);
            Assert.Equal(s[1], f.V, 1e-9);
            Assert.Equal(pNew[0, 0], f.P00, 1e-9);
            Assert.Equal(0.5 * (pNew[0, 1] + pNew[1, 0]), f.P01, 1e-9);
            Assert.Equal(pNew[1, 1], f.P11, 1e-9);
        }
    }

    [Fact]
    public void ThreeAxisFilters_EqualTheSixStateFilter_UnderIsotropicNoise()
    {
        // The justification of the per-axis design: with R = r I3 and Q = Q1 (x) I3 the 6-state filter's
        // covariance stays block-diagonal, so three 2x2 filters give exactly its result.
        var rng = new Random(3);
        var m = Matrix<double>.Build;
        var dt = 1.0 / 120;
        var qa = 25.0;
        var r = 0.25e-6;
        var step = AxisTransition.ConstantVelocity(dt, qa);
        var a1 = m.DenseOfArray(new[,] { { 1.0, dt }, { 0.0, 1.0 } });
        var q1 = m.DenseOfArray(new[,] { { step.Q00, step.Q01 }, { step.Q01, step.Q11 } });
        // State order x, vx, y, vy, z, vz.
        var a = m.Dense(6, 6);
        var q = m.Dense(6, 6);
        var h = m.Dense(3, 6);
        for (var ax = 0; ax < 3; ax++)
        {
            a.SetSubMatrix(2 * ax, 2 * ax, a1);
            q.SetSubMatrix(2 * ax, 2 * ax, q1);
            h[ax, 2 * ax] = 1.0;
        }
        var rr = m.DenseIdentity(3) * r;
        var s = Vector<double>.Build.Dense(6);
        var p = m.DenseDiagonal(6, 6, i => i % 2 == 0 ? r : 1.0);
        var f = new MarkerKalmanFilter();
        f.Initialize(Vec3.Zero, Vec3.Zero, r, 0, 1.0);
        for (var t = 0; t < 100; t++)
        {
            var z = new Vec3(Math.Sin(t * 0.05), Math.Cos(t * 0.03), 0.1 * t * dt) + new Vec3(rng.NextDouble(), rng.NextDouble(), rng.NextDouble()) * 1e-3;
            s = a * s;
            p = a * p * a.Transpose() + q;
            f.Predict(step, Vec3.Zero);
            if (t % 7 == 3)
            {
                continue; // missing: the update is skipped
            }
            var zv = Vector<double>.Build.Dense([z.X, z.Y, z.Z]);
            var k = p * h.Transpose() * (h * p * h.Transpose() + rr).Inverse();
            s += k * (zv - h * s);
            p = (m.DenseIdentity(6) - k * h) * p;
            f.UpdatePosition(z, r);
        }
        Assert.Equal(s[0], f.X.X, 1e-9);
        Assert.Equal(s[3], f.V.Y, 1e-7);
        Assert.Equal(s[4], f.X.Z, 1e-9);
        for (var ax = 0; ax < 3; ax++)
        {
            // Every axis has the same 2x2 covariance: the marker filter keeps one.
            Assert.Equal(p[2 * ax, 2 * ax], f.P00, 1e-15);
            Assert.Equal(p[2 * ax, 2 * ax + 1], f.P01, 1e-13);
            Assert.Equal(p[2 * ax + 1, 2 * ax + 1], f.P11, 1e-9);
        }
        Assert.Equal(0.0, p[0, 2], 1e-18); // no coupling between axes
    }

    [Fact]
    public void MarkerFilter_EqualsThreeAxisFilters()
    {
        var rng = new Random(5);
        var marker = new MarkerKalmanFilter();
        marker.Initialize(new Vec3(0.1, 0.2, 0.3), new Vec3(1, -1, 0.5), 1e-6, 0, 1);
        var axes = new[] { marker.Axis(0), marker.Axis(1), marker.Axis(2) };
        for (var t = 0; t < 200; t++)
        {
            var step = t % 5 == 0 ? AxisTransition.Coasting(0.01, 0.02 * (t % 7), 0.15, 30) : AxisTransition.ConstantVelocity(0.01, 30);
            var u = new Vec3(0.1, 0, -0.2);
            marker.Predict(step, u);
            for (var a = 0; a < 3; a++)
            {
                axes[a].Predict(step, u[a]);
            }
            var z = new Vec3(rng.NextDouble(), rng.NextDouble(), rng.NextDouble());
            if (t % 3 == 0)
            {
                var zv = new Vec3(rng.NextDouble(), rng.NextDouble(), rng.NextDouble());
                marker.UpdatePositionAndVelocity(z, zv, 1e-6, 1e-5, 1e-2);
                for (var a = 0; a < 3; a++)
                {
                    axes[a].UpdatePositionAndVelocity(z[a], zv[a], 1e-6, 1e-5, 1e-2);
                }
            }
            else if (t % 3 == 1)
            {
                marker.UpdatePosition(z, 1e-6);
                for (var a = 0; a < 3; a++)
                {
                    axes[a].UpdatePosition(z[a], 1e-6);
                }
            }
            for (var a = 0; a < 3; a++)
            {
                Assert.Equal(axes[a].X, marker.X[a], 1e-12);
                Assert.Equal(axes[a].V, marker.V[a], 1e-9);
                Assert.Equal(axes[a].P00, marker.P00, 1e-18);
                Assert.Equal(axes[a].P11, marker.P11, 1e-12);
            }
        }
    }

    [Fact]
    public void Predict_WithoutUpdates_CovarianceGrows()
    {
        var f = new AxisKalmanFilter();
        f.Initialize(0, 1, 1e-6, 0, 0.01);
        var previous = f.P00;
        for (var i = 0; i < 50; i++)
        {
            f.Predict(AxisTransition.ConstantVelocity(0.01, 10));
            Assert.True(f.P00 > previous);
            previous = f.P00;
        }
        Assert.Equal(0.5, f.X, 1e-12);
    }

    [Fact]
    public void Coasting_InfiniteTau_IsThePapersTransition()
    {
        var cv = AxisTransition.ConstantVelocity(0.02, 3);
        var coast = AxisTransition.Coasting(0.02, 0.5, double.PositiveInfinity, 3);
        Assert.Equal(cv, coast);
    }

    [Fact]
    public void Coasting_VelocityFadesAsGaussianOfTimeSinceUpdate()
    {
        const double dt = 0.01;
        const double tau = 0.15;
        var f = new AxisKalmanFilter();
        f.Initialize(0, 2.0, 0, 0, 0);
        for (var n = 0; n < 30; n++)
        {
            f.Predict(AxisTransition.Coasting(dt, n * dt, tau, 0));
        }
        var s = 30 * dt;
        Assert.Equal(2.0 * Math.Exp(-s * s / (2 * tau * tau)), f.V, 1e-12);
        // The position approaches x0 + v0 tau sqrt(pi/2) (the integral of the fade).
        var integral = 0.0;
        for (var n = 0; n < 30; n++)
        {
            var mid = (n + 0.5) * dt;
            integral += dt * Math.Exp(-mid * mid / (2 * tau * tau));
        }
        Assert.Equal(2.0 * integral, f.X, 1e-9);
    }
}
