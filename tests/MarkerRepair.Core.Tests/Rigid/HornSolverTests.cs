using FsCheck.Xunit;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Tests;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class HornSolverTests
{
    [Property(MaxTest = 300)]
    public bool TrySolve_RecoversRandomRigidTransform_NoiseFree(int seed, byte extraPoints)
    {
        var rng = new Random(seed);
        var n = 3 + extraPoints % 10;
        var template = RandomGeometry.PointSet(rng, n, 0.15);
        var q = RandomGeometry.UnitQuaternion(rng);
        var t = RandomGeometry.Vector(rng, 3.0);
        var truth = new RigidTransform(q, t);
        var measured = new Vec3[n];
        for (var i = 0; i < n; i++)
        {
            measured[i] = truth.Apply(template[i]);
        }
        Assert.True(HornSolver.TrySolve(template, measured, [], out var fit));
        return RandomGeometry.Angle(fit.Pose.Rotation, q) < 1e-7
            && (fit.Pose.Translation - t).Length < 1e-9
            && fit.RmsResidualMetres < 1e-9
            && fit.PointCount == n
            && Math.Abs(fit.Pose.Rotation.X * fit.Pose.Rotation.X + fit.Pose.Rotation.Y * fit.Pose.Rotation.Y
                        + fit.Pose.Rotation.Z * fit.Pose.Rotation.Z + fit.Pose.Rotation.W * fit.Pose.Rotation.W - 1) < 1e-12;
    }

    [Property(MaxTest = 200)]
    public bool TrySolve_WithNoiseAndWeights_MatchesKabschSvdOracle(int seed)
    {
        var rng = new Random(seed);
        var n = 3 + rng.Next(8);
        var template = RandomGeometry.PointSet(rng, n, 0.12);
        var truth = new RigidTransform(RandomGeometry.UnitQuaternion(rng), RandomGeometry.Vector(rng, 2.0));
        var measured = new Vec3[n];
        var weights = new double[n];
        for (var i = 0; i < n; i++)
        {
            measured[i] = truth.Apply(template[i]) + RandomGeometry.Gaussian(rng, 0.002);
            weights[i] = 0.1 + rng.NextDouble();
        }
        Assert.True(HornSolver.TrySolve(template, measured, weights, out var fit));
        var (rOracle, tOracle) = Kabsch(template, measured, weights);
        var r = Mat3.FromQuat(fit.Pose.Rotation);
        for (var i = 0; i < 3; i++)
        {
            for (var j = 0; j < 3; j++)
            {
                if (Math.Abs(r[i, j] - rOracle[i, j]) > 1e-8)
                {
                    return false;
                }
            }
        }
        // The optimum: no other pose has a lower weighted residual; and close to the truth given 2 mm noise.
        return (fit.Pose.Translation - tOracle).Length < 1e-8
            && RandomGeometry.Angle(fit.Pose.Rotation, truth.Rotation) < 0.2
            && Math.Abs(fit.RmsResidualMetres - WeightedRms(fit.Pose, template, measured, weights)) < 1e-12;
    }

    [Fact]
    public void NMatrix_LargestEigenvector_MatchesMathNetEvd()
    {
        var rng = new Random(11);
        for (var trial = 0; trial < 100; trial++)
        {
            var n = 4 + rng.Next(5);
            var template = RandomGeometry.PointSet(rng, n, 0.1);
            var truth = new RigidTransform(RandomGeometry.UnitQuaternion(rng), RandomGeometry.Vector(rng, 1));
            var measured = new Vec3[n];
            for (var i = 0; i < n; i++)
            {
                measured[i] = truth.Apply(template[i]) + RandomGeometry.Gaussian(rng, 0.003);
            }
            // Horn's N from the centred cross-covariance, written out here independently.
            var ca = Mean(template);
            var cb = Mean(measured);
            var s = new double[3, 3];
            for (var i = 0; i < n; i++)
            {
                var a = template[i] - ca;
                var b = measured[i] - cb;
                for (var r = 0; r < 3; r++)
                {
                    for (var c = 0; c < 3; c++)
                    {
                        s[r, c] += a[r] * b[c];
                    }
                }
            }
            double sxx = s[0, 0], sxy = s[0, 1], sxz = s[0, 2], syx = s[1, 0], syy = s[1, 1], syz = s[1, 2], szx = s[2, 0], szy = s[2, 1], szz = s[2, 2];
            var nm = Matrix<double>.Build.DenseOfArray(new[,]
            {
                { sxx + syy + szz, syz - szy, szx - sxz, sxy - syx },
                { syz - szy, sxx - syy - szz, sxy + syx, szx + sxz },
                { szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy },
                { sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz },
            });
            var evd = nm.Evd(Symmetricity.Symmetric);
            var top = 0;
            for (var i = 1; i < 4; i++)
            {
                if (evd.EigenValues[i].Real > evd.EigenValues[top].Real)
                {
                    top = i;
                }
            }
            var e = evd.EigenVectors.Column(top);
            var expected = new Quat(e[1], e[2], e[3], e[0]);

            Assert.True(HornSolver.TrySolve(template, measured, [], out var fit));
            Assert.True(RandomGeometry.Angle(fit.Pose.Rotation, expected) < 1e-8, $"trial {trial}");
        }
    }

    [Fact]
    public void TrySolve_SkipsMissingPointsAndZeroWeights()
    {
        var rng = new Random(3);
        var template = RandomGeometry.PointSet(rng, 6, 0.1);
        var truth = new RigidTransform(RandomGeometry.UnitQuaternion(rng), new Vec3(1, 2, 3));
        var measured = new Vec3[6];
        for (var i = 0; i < 6; i++)
        {
            measured[i] = truth.Apply(template[i]);
        }
        measured[1] = Vec3.Missing;
        measured[4] = new Vec3(100, 100, 100); // an outlier given no weight
        var weights = new double[] { 1, 1, 1, 1, 0, 1 };
        Assert.True(HornSolver.TrySolve(template, measured, weights, out var fit));
        Assert.Equal(4, fit.PointCount);
        Assert.True(RandomGeometry.Angle(fit.Pose.Rotation, truth.Rotation) < 1e-8);
        Assert.True((fit.Pose.Translation - truth.Translation).Length < 1e-9);
    }

    [Fact]
    public void TrySolve_TwoPointsWithoutPrior_Fails()
    {
        Vec3[] template = [new(0, 0, 0), new(0.1, 0, 0), new(0.2, 0, 0)];
        Vec3[] measured = [new(1, 0, 0), new(1, 0.1, 0), new(1, 0.2, 0)];
        Assert.False(HornSolver.TrySolve(template.AsSpan(0, 2), measured.AsSpan(0, 2), [], out _));
        Assert.False(HornSolver.TrySolve(template, measured, [], out _)); // collinear
        Assert.False(HornSolver.TrySolve(ReadOnlySpan<Vec3>.Empty, ReadOnlySpan<Vec3>.Empty, [], out _));
    }

    [Property(MaxTest = 200)]
    public bool TrySolve_TwoPointsPlusPrior_AlignsTheAxisAndTakesTheTwistFromThePrior(int seed)
    {
        var rng = new Random(seed);
        var q = RandomGeometry.UnitQuaternion(rng);
        var truth = new RigidTransform(q, RandomGeometry.Vector(rng, 2));
        Vec3[] template = [RandomGeometry.Vector(rng, 0.1), RandomGeometry.Vector(rng, 0.1) + new Vec3(0.15, 0, 0)];
        Vec3[] measured = [truth.Apply(template[0]), truth.Apply(template[1])];
        var axis = (template[1] - template[0]).Normalized();

        // The prior is the truth turned by up to 0.5 rad about the bone (twist) and 0.3 rad off it.
        var twistError = Quat.FromAxisAngle(axis, rng.NextDouble() - 0.5);
        var prior = q * twistError;
        Assert.True(HornSolver.TrySolve(template, measured, [], HornOptions.WithPrior(prior), out var fit));
        Assert.True(fit.UsedPrior);
        // The points are matched exactly ...
        var exact = (fit.Pose.Apply(template[0]) - measured[0]).Length < 1e-5 && (fit.Pose.Apply(template[1]) - measured[1]).Length < 1e-5;
        // ... and with a prior that differs only by twist, the prior's twist is kept.
        var keepsPrior = RandomGeometry.Angle(fit.Pose.Rotation, prior) < 1e-3;

        // A prior also wrong off the axis (0.3 rad): the axis still follows the points.
        var offAxis = q * twistError * Quat.FromAxisAngle(new Vec3(0, 0, 1), 0.3);
        Assert.True(HornSolver.TrySolve(template, measured, [], HornOptions.WithPrior(offAxis), out var fit2));
        var length = (template[1] - template[0]).Length;
        var axisError = (fit2.Pose.Apply(template[1]) - fit2.Pose.Apply(template[0]) - (measured[1] - measured[0])).Length / length;
        Assert.True(exact, "points not matched");
        Assert.True(keepsPrior, $"twist not the prior's: {RandomGeometry.Angle(fit.Pose.Rotation, prior)}");
        Assert.True(axisError < 1e-3, $"axis error {axisError}");
        var axisFollowsPoints = axisError < 1e-3;
        return exact && keepsPrior && axisFollowsPoints;
    }

    [Fact]
    public void TrySolve_OnePointPlusPrior_TakesThePriorRotation()
    {
        var prior = Quat.FromAxisAngle(new Vec3(1, 2, 3), 0.7);
        Vec3[] template = [new(0.05, 0, 0)];
        Vec3[] measured = [new(1, 1, 1)];
        Assert.True(HornSolver.TrySolve(template, measured, [], HornOptions.WithPrior(prior), out var fit));
        Assert.True(RandomGeometry.Angle(fit.Pose.Rotation, prior) < 1e-12);
        Assert.True((fit.Pose.Apply(template[0]) - measured[0]).Length < 1e-12);
    }

    [Fact]
    public void TrySolve_AllocatesNothingAfterWarmUp()
    {
        var rng = new Random(5);
        var template = RandomGeometry.PointSet(rng, 8, 0.1);
        var measured = new Vec3[8];
        var weights = new double[8];
        var truth = new RigidTransform(RandomGeometry.UnitQuaternion(rng), new Vec3(1, 0, 0));
        for (var i = 0; i < 8; i++)
        {
            measured[i] = truth.Apply(template[i]) + RandomGeometry.Gaussian(rng, 0.001);
            weights[i] = 1;
        }
        var options = HornOptions.WithPrior(truth.Rotation);
        var sink = 0.0;
        for (var i = 0; i < 100; i++)
        {
            HornSolver.TrySolve(template, measured, weights, out var f);
            HornSolver.TrySolve(template.AsSpan(0, 2), measured.AsSpan(0, 2), weights.AsSpan(0, 2), options, out var g);
            sink += f.RmsResidualMetres + g.RmsResidualMetres;
        }
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 10_000; i++)
            {
                HornSolver.TrySolve(template, measured, weights, out var f);
                HornSolver.TrySolve(template.AsSpan(0, 2), measured.AsSpan(0, 2), weights.AsSpan(0, 2), options, out var g);
                sink += f.RmsResidualMetres + g.RmsResidualMetres;
            }
        });
        Assert.Equal(0, allocated);
        Assert.True(sink > 0);
    }

    private static (Mat3 R, Vec3 T) Kabsch(Vec3[] a, Vec3[] b, double[] w)
    {
        double sw = 0;
        var ca = Vec3.Zero;
        var cb = Vec3.Zero;
        for (var i = 0; i < a.Length; i++)
        {
            sw += w[i];
            ca += w[i] * a[i];
            cb += w[i] * b[i];
        }
        ca /= sw;
        cb /= sw;
        var h = Matrix<double>.Build.Dense(3, 3);
        for (var i = 0; i < a.Length; i++)
        {
            var p = a[i] - ca;
            var q = b[i] - cb;
            for (var r = 0; r < 3; r++)
            {
                for (var c = 0; c < 3; c++)
                {
                    h[r, c] += w[i] * p[r] * q[c];
                }
            }
        }
        var svd = h.Svd(true);
        var v = svd.VT.Transpose();
        var ut = svd.U.Transpose();
        var d = Matrix<double>.Build.DenseIdentity(3);
        d[2, 2] = Math.Sign((v * ut).Determinant());
        var rm = v * d * ut;
        var r3 = new Mat3(rm[0, 0], rm[0, 1], rm[0, 2], rm[1, 0], rm[1, 1], rm[1, 2], rm[2, 0], rm[2, 1], rm[2, 2]);
        return (r3, cb - r3.Multiply(ca));
    }

    private static double WeightedRms(RigidTransform pose, Vec3[] a, Vec3[] b, double[] w)
    {
        double s = 0, sw = 0;
        for (var i = 0; i < a.Length; i++)
        {
            s += w[i] * (pose.Apply(a[i]) - b[i]).LengthSquared;
            sw += w[i];
        }
        return Math.Sqrt(s / sw);
    }

    private static Vec3 Mean(Vec3[] p)
    {
        var s = Vec3.Zero;
        foreach (var x in p)
        {
            s += x;
        }
        return s / p.Length;
    }
}
