namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Eigen decomposition of a 4x4 real symmetric matrix by cyclic Jacobi rotations, on the stack:
/// no allocation. Used by <see cref="HornSolver"/> for the quaternion of the largest eigenvalue.
/// </summary>
internal static class SymmetricEigen4
{
    private const int MaxSweeps = 32;

    /// <summary>
    /// Finds the largest eigenvalue of the symmetric matrix <paramref name="matrix"/> (row-major, 16
    /// values; destroyed: on return its diagonal holds the eigenvalues) and a unit eigenvector for it.
    /// </summary>
    /// <returns>The largest eigenvalue.</returns>
    public static double Largest(Span<double> matrix, Span<double> eigenvector)
    {
        Span<double> v = stackalloc double[16];
        Diagonalise(matrix, v);
        var best = 0;
        for (var i = 1; i < 4; i++)
        {
            if (matrix[i * 5] > matrix[best * 5])
            {
                best = i;
            }
        }
        var norm = 0.0;
        for (var k = 0; k < 4; k++)
        {
            eigenvector[k] = v[k * 4 + best];
            norm += eigenvector[k] * eigenvector[k];
        }
        norm = Math.Sqrt(norm);
        for (var k = 0; k < 4; k++)
        {
            eigenvector[k] /= norm;
        }
        return matrix[best * 5];
    }

    /// <summary>
    /// Diagonalises <paramref name="a"/> in place (A = V D Vᵀ): on return the diagonal of
    /// <paramref name="a"/> holds the eigenvalues and column j of <paramref name="v"/> (row-major) the
    /// unit eigenvector of eigenvalue j.
    /// </summary>
    public static void Diagonalise(Span<double> a, Span<double> v)
    {
        v.Clear();
        v[0] = v[5] = v[10] = v[15] = 1.0;
        var frob = 0.0;
        for (var i = 0; i < 16; i++)
        {
            frob += a[i] * a[i];
        }
        if (frob == 0 || !double.IsFinite(frob))
        {
            return;
        }
        var tolerance = frob * 1e-32;
        for (var sweep = 0; sweep < MaxSweeps; sweep++)
        {
            var off = 0.0;
            for (var p = 0; p < 3; p++)
            {
                for (var q = p + 1; q < 4; q++)
                {
                    off += a[p * 4 + q] * a[p * 4 + q];
                }
            }
            if (off <= tolerance)
            {
                return;
            }
            for (var p = 0; p < 3; p++)
            {
                for (var q = p + 1; q < 4; q++)
                {
                    Rotate(a, v, p, q);
                }
            }
        }
    }

    private static void Rotate(Span<double> a, Span<double> v, int p, int q)
    {
        var apq = a[p * 4 + q];
        if (apq == 0)
        {
            return;
        }
        var app = a[p * 5];
        var aqq = a[q * 5];
        // cot(2 phi) = (aqq - app) / (2 apq); t = tan(phi), the smaller root of t^2 + 2 t theta - 1 = 0.
        var theta = (aqq - app) / (2.0 * apq);
        var t = Math.Abs(theta) > 1e150
            ? 0.5 / theta
            : Math.Sign(theta == 0 ? 1.0 : theta) / (Math.Abs(theta) + Math.Sqrt(theta * theta + 1.0));
        var c = 1.0 / Math.Sqrt(t * t + 1.0);
        var s = t * c;
        // A <- A J (columns p, q), then A <- J^T A (rows p, q), V <- V J.
        for (var k = 0; k < 4; k++)
        {
            var akp = a[k * 4 + p];
            var akq = a[k * 4 + q];
            a[k * 4 + p] = c * akp - s * akq;
            a[k * 4 + q] = s * akp + c * akq;
        }
        for (var k = 0; k < 4; k++)
        {
            var apk = a[p * 4 + k];
            var aqk = a[q * 4 + k];
            a[p * 4 + k] = c * apk - s * aqk;
            a[q * 4 + k] = s * apk + c * aqk;
        }
        a[p * 4 + q] = 0;
        a[q * 4 + p] = 0;
        for (var k = 0; k < 4; k++)
        {
            var vkp = v[k * 4 + p];
            var vkq = v[k * 4 + q];
            v[k * 4 + p] = c * vkp - s * vkq;
            v[k * 4 + q] = s * vkp + c * vkq;
        }
    }
}
