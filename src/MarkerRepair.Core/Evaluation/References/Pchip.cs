using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation.References;

/// <summary>
/// Offline reference: the monotone piecewise cubic Hermite interpolant (PCHIP, Fritsch and Carlson 1980)
/// through every measured sample, each axis on its own, with the knot slopes of Fritsch and Butland
/// (1984) as in MATLAB's pchip and SciPy's PchipInterpolator: at an interior knot the weighted harmonic
/// mean of the neighbouring secants, zero where they differ in sign (a local extremum); at the end knots
/// the shape-preserving three-point formula. Monotone data give a monotone fill and linear data are
/// reproduced exactly. Gaps at the start or end of the track (one side only) stay missing.
/// </summary>
internal static class Pchip
{
    /// <summary>Copies <paramref name="input"/> to <paramref name="output"/> with the interior gaps filled.</summary>
    public static void Fill(ReadOnlySpan<Vec3> input, Span<Vec3> output)
    {
        Guard.SameLength(input, output);
        var knots = 0;
        for (var i = 0; i < input.Length; i++)
        {
            if (input[i].IsValid)
            {
                output[i] = input[i];
                knots++;
            }
            else
            {
                output[i] = Vec3.Missing;
            }
        }
        if (knots < 2)
        {
            return;
        }
        var x = new double[knots];
        var y = new double[3 * knots];
        var d = new double[3 * knots];
        var k = 0;
        for (var i = 0; i < input.Length; i++)
        {
            if (input[i].IsValid)
            {
                x[k] = i;
                y[k] = input[i].X;
                y[knots + k] = input[i].Y;
                y[2 * knots + k] = input[i].Z;
                k++;
            }
        }
        for (var axis = 0; axis < 3; axis++)
        {
            Slopes(x, y.AsSpan(axis * knots, knots), d.AsSpan(axis * knots, knots));
        }
        for (var j = 0; j + 1 < knots; j++)
        {
            var a = (int)x[j];
            var b = (int)x[j + 1];
            for (var i = a + 1; i < b; i++)
            {
                output[i] = new Vec3(
                    Hermite(x[j], x[j + 1], y[j], y[j + 1], d[j], d[j + 1], i),
                    Hermite(x[j], x[j + 1], y[knots + j], y[knots + j + 1], d[knots + j], d[knots + j + 1], i),
                    Hermite(x[j], x[j + 1], y[2 * knots + j], y[2 * knots + j + 1], d[2 * knots + j], d[2 * knots + j + 1], i));
            }
        }
    }

    /// <summary>The PCHIP slope at each knot. <paramref name="x"/> strictly increasing, at least two knots.</summary>
    public static void Slopes(ReadOnlySpan<double> x, ReadOnlySpan<double> y, Span<double> d)
    {
        var n = x.Length;
        if (n < 2)
        {
            if (n == 1)
            {
                d[0] = 0;
            }
            return;
        }
        if (n == 2)
        {
            d[0] = d[1] = (y[1] - y[0]) / (x[1] - x[0]);
            return;
        }
        for (var k = 1; k < n - 1; k++)
        {
            var h0 = x[k] - x[k - 1];
            var h1 = x[k + 1] - x[k];
            var s0 = (y[k] - y[k - 1]) / h0;
            var s1 = (y[k + 1] - y[k]) / h1;
            if (s0 * s1 <= 0)
            {
                d[k] = 0;
            }
            else
            {
                var w1 = 2 * h1 + h0;
                var w2 = h1 + 2 * h0;
                d[k] = (w1 + w2) / (w1 / s0 + w2 / s1);
            }
        }
        d[0] = EndSlope(x[1] - x[0], x[2] - x[1], (y[1] - y[0]) / (x[1] - x[0]), (y[2] - y[1]) / (x[2] - x[1]));
        d[n - 1] = EndSlope(
            x[n - 1] - x[n - 2],
            x[n - 2] - x[n - 3],
            (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]),
            (y[n - 2] - y[n - 3]) / (x[n - 2] - x[n - 3]));
    }

    /// <summary>The cubic Hermite segment between two knots, evaluated at <paramref name="t"/>.</summary>
    public static double Hermite(double x0, double x1, double y0, double y1, double d0, double d1, double t)
    {
        var h = x1 - x0;
        var s = (t - x0) / h;
        var s2 = s * s;
        var s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * d1;
    }

    /// <summary>Three-point end slope, kept shape-preserving: <paramref name="h0"/> and <paramref name="s0"/>
    /// belong to the end interval, <paramref name="h1"/> and <paramref name="s1"/> to its neighbour.</summary>
    private static double EndSlope(double h0, double h1, double s0, double s1)
    {
        var d = ((2 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
        if (Math.Sign(d) != Math.Sign(s0))
        {
            return 0;
        }
        if (Math.Sign(s0) != Math.Sign(s1) && Math.Abs(d) > Math.Abs(3 * s0))
        {
            return 3 * s0;
        }
        return d;
    }
}
