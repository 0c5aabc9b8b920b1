using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Model;

/// <summary>
/// SCoRE, the symmetrical centre of rotation estimation (Ehrig et al., J. Biomech. 39, 2006): the
/// points c_a (in segment A's frame) and c_b (in B's) minimising
/// sum_t |R_a(t) c_a + t_a(t) - R_b(t) c_b - t_b(t)|^2, a linear least-squares problem in six
/// unknowns solved with MathNet. A small Tikhonov term pulls the solution toward the midpoint of the
/// two segments, which fixes the free direction of a pure hinge at the point of the axis nearest to
/// it. Calibration time only.
/// </summary>
internal static class JointCentreEstimator
{
    private const double Regularisation = 1e-4;

    public static bool TryEstimate(ReadOnlySpan<RigidTransform> posesA, ReadOnlySpan<RigidTransform> posesB, double minRelativeRotationRadians, out JointCentreEstimate estimate)
    {
        estimate = default;
        var frames = 0;
        var reference = Quat.Missing;
        double qx = 0, qy = 0, qz = 0, qw = 0;
        var midA = Vec3.Zero;
        var midB = Vec3.Zero;
        for (var t = 0; t < posesA.Length; t++)
        {
            var a = posesA[t];
            var b = posesB[t];
            if (!a.IsValid || !b.IsValid)
            {
                continue;
            }
            frames++;
            var rel = a.Rotation.Conjugate() * b.Rotation;
            if (!reference.IsValid)
            {
                reference = rel;
            }
            rel = rel.NearestTo(reference);
            qx += rel.X;
            qy += rel.Y;
            qz += rel.Z;
            qw += rel.W;
            var mid = 0.5 * (a.Translation + b.Translation);
            midA += a.ApplyInverse(mid);
            midB += b.ApplyInverse(mid);
        }
        if (frames < 10)
        {
            return false;
        }
        var mean = new Quat(qx, qy, qz, qw).Normalized();
        double angleSquares = 0;
        for (var t = 0; t < posesA.Length; t++)
        {
            var a = posesA[t];
            var b = posesB[t];
            if (!a.IsValid || !b.IsValid)
            {
                continue;
            }
            var rel = a.Rotation.Conjugate() * b.Rotation;
            var angle = 2 * Math.Acos(Math.Min(1.0, Math.Abs(Quat.Dot(rel, mean))));
            angleSquares += angle * angle;
        }
        if (Math.Sqrt(angleSquares / frames) < minRelativeRotationRadians)
        {
            return false;
        }
        midA /= frames;
        midB /= frames;

        // Normal equations of [R_a, -R_b] [c_a; c_b] = t_b - t_a, plus lambda * (x - x0).
        Span<double> ata = stackalloc double[36];
        Span<double> aty = stackalloc double[6];
        Span<double> row = stackalloc double[6];
        for (var t = 0; t < posesA.Length; t++)
        {
            var a = posesA[t];
            var b = posesB[t];
            if (!a.IsValid || !b.IsValid)
            {
                continue;
            }
            var ra = Mat3.FromQuat(a.Rotation);
            var rb = Mat3.FromQuat(b.Rotation);
            var y = b.Translation - a.Translation;
            for (var r = 0; r < 3; r++)
            {
                for (var c = 0; c < 3; c++)
                {
                    row[c] = ra[r, c];
                    row[c + 3] = -rb[r, c];
                }
                for (var i = 0; i < 6; i++)
                {
                    for (var j = i; j < 6; j++)
                    {
                        ata[i * 6 + j] += row[i] * row[j];
                    }
                    aty[i] += row[i] * y[r];
                }
            }
        }
        var normal = Matrix<double>.Build.Dense(6, 6);
        var rhs = Vector<double>.Build.Dense(6);
        for (var i = 0; i < 6; i++)
        {
            for (var j = i; j < 6; j++)
            {
                normal[i, j] = normal[j, i] = ata[i * 6 + j];
            }
            rhs[i] = aty[i];
        }
        var lambda = Regularisation * frames;
        var x0 = new[] { midA.X, midA.Y, midA.Z, midB.X, midB.Y, midB.Z };
        for (var i = 0; i < 6; i++)
        {
            normal[i, i] += lambda;
            rhs[i] += lambda * x0[i];
        }
        var x = normal.Cholesky().Solve(rhs);
        var ca = new Vec3(x[0], x[1], x[2]);
        var cb = new Vec3(x[3], x[4], x[5]);
        double sum = 0;
        for (var t = 0; t < posesA.Length; t++)
        {
            var a = posesA[t];
            var b = posesB[t];
            if (a.IsValid && b.IsValid)
            {
                sum += (a.Apply(ca) - b.Apply(cb)).LengthSquared;
            }
        }
        estimate = new JointCentreEstimate(ca, cb, Math.Sqrt(sum / frames), frames);
        return true;
    }

}
