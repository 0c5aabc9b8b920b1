using MarkerRepair.Core.Rigid;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class SymmetricEigen4Tests
{
    [Theory]
    [InlineData(1)]
    [InlineData(2)]
    [InlineData(3)]
    [InlineData(4)]
    [InlineData(5)]
    public void Largest_MatchesMathNetEvd_OnRandomSymmetricMatrices(int seed)
    {
        var rng = new Random(seed);
        for (var trial = 0; trial < 200; trial++)
        {
            var a = new double[16];
            for (var i = 0; i < 4; i++)
            {
                for (var j = i; j < 4; j++)
                {
                    a[i * 4 + j] = a[j * 4 + i] = rng.NextDouble() * 2 - 1;
                }
            }
            var m = Matrix<double>.Build.Dense(4, 4, (i, j) => a[i * 4 + j]);
            var evd = m.Evd(Symmetricity.Symmetric);
            var values = evd.EigenValues;
            var top = 0;
            for (var i = 1; i < 4; i++)
            {
                if (values[i].Real > values[top].Real)
                {
                    top = i;
                }
            }
            var expected = evd.EigenVectors.Column(top);

            var v = new double[4];
            var lambda = SymmetricEigen4.Largest(a, v);

            Assert.Equal(values[top].Real, lambda, 10);
            var dot = 0.0;
            for (var k = 0; k < 4; k++)
            {
                dot += v[k] * expected[k];
            }
            Assert.True(Math.Abs(Math.Abs(dot) - 1) < 1e-8, $"trial {trial}: |v . v_mathnet| = {Math.Abs(dot)}");
        }
    }

    [Fact]
    public void Diagonalise_ReconstructsTheMatrix()
    {
        var rng = new Random(7);
        var a = new double[16];
        for (var i = 0; i < 4; i++)
        {
            for (var j = i; j < 4; j++)
            {
                a[i * 4 + j] = a[j * 4 + i] = rng.NextDouble() * 10 - 5;
            }
        }
        var original = (double[])a.Clone();
        var v = new double[16];
        SymmetricEigen4.Diagonalise(a, v);
        for (var i = 0; i < 4; i++)
        {
            for (var j = 0; j < 4; j++)
            {
                var s = 0.0;
                for (var k = 0; k < 4; k++)
                {
                    s += v[i * 4 + k] * a[k * 5] * v[j * 4 + k];
                }
                Assert.Equal(original[i * 4 + j], s, 10);
            }
        }
    }

    [Fact]
    public void Largest_OfDiagonalMatrix_IsItsLargestEntry()
    {
        var a = new double[16];
        a[0] = 1;
        a[5] = -3;
        a[10] = 7;
        a[15] = 2;
        var v = new double[4];
        Assert.Equal(7, SymmetricEigen4.Largest(a, v));
        Assert.Equal(1, Math.Abs(v[2]), 12);
    }
}
