using MarkerRepair.Core.Evaluation.References;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Evaluation;

public sealed class ReferenceTests
{
    private static Vec3[] Linear(int n, Vec3 start, Vec3 step)
    {
        var track = new Vec3[n];
        for (var i = 0; i < n; i++)
        {
            track[i] = start + step * i;
        }
        return track;
    }

    private static Vec3[] WithGaps(Vec3[] track, params (int Start, int Length)[] gaps)
    {
        var copy = (Vec3[])track.Clone();
        foreach (var (start, length) in gaps)
        {
            copy.AsSpan(start, length).Fill(Vec3.Missing);
        }
        return copy;
    }

    [Fact]
    public void LinearAndPchip_AreExactOnLinearMotion()
    {
        var truth = Linear(100, new Vec3(1, 2, 3), new Vec3(0.01, -0.02, 0.005));
        var input = WithGaps(truth, (10, 5), (40, 30), (71, 1));
        var linear = new Vec3[100];
        var pchip = new Vec3[100];
        LinearInterpolation.Fill(input, linear);
        Pchip.Fill(input, pchip);
        for (var i = 0; i < truth.Length; i++)
        {
            Assert.True(Vec3.Distance(truth[i], linear[i]) < 1e-12, $"linear at {i}");
            Assert.True(Vec3.Distance(truth[i], pchip[i]) < 1e-12, $"pchip at {i}");
        }
    }

    [Fact]
    public void ConstantVelocity_IsExactOnLinearMotion_HoldLastIsNot()
    {
        var truth = Linear(60, Vec3.Zero, new Vec3(0.001, 0, 0));
        var input = WithGaps(truth, (20, 10), (50, 10));
        var cv = new Vec3[60];
        var hold = new Vec3[60];
        ConstantVelocity.Fill(input, cv);
        HoldLast.Fill(input, hold);
        for (var i = 0; i < truth.Length; i++)
        {
            Assert.True(Vec3.Distance(truth[i], cv[i]) < 1e-12, $"const-velocity at {i}");
        }
        Assert.Equal(truth[19], hold[25]);
        Assert.Equal(truth[49], hold[59]);
        Assert.Equal(0.006, Vec3.Distance(truth[25], hold[25]), 12);
    }

    [Fact]
    public void Causal_References_UseOnlyThePast()
    {
        var input = new[] { Vec3.Missing, new Vec3(1, 0, 0), Vec3.Missing, new Vec3(3, 0, 0), new Vec3(4, 0, 0), Vec3.Missing, Vec3.Missing };
        var hold = new Vec3[input.Length];
        var cv = new Vec3[input.Length];
        HoldLast.Fill(input, hold);
        ConstantVelocity.Fill(input, cv);
        Assert.False(hold[0].IsValid);
        Assert.False(cv[0].IsValid);
        Assert.Equal(new Vec3(1, 0, 0), hold[2]);
        Assert.Equal(new Vec3(1, 0, 0), cv[2]); // one sample only: held
        Assert.Equal(new Vec3(4, 0, 0), hold[6]);
        Assert.Equal(new Vec3(5, 0, 0), cv[5]); // velocity from frames 3 and 4
        Assert.Equal(new Vec3(6, 0, 0), cv[6]);
    }

    [Fact]
    public void ConstantVelocity_UsesTheTimeBetweenTheLastTwoSamples()
    {
        var input = new[] { new Vec3(0, 0, 0), Vec3.Missing, new Vec3(2, 0, 0), Vec3.Missing, Vec3.Missing };
        var cv = new Vec3[input.Length];
        ConstantVelocity.Fill(input, cv);
        Assert.Equal(new Vec3(0, 0, 0), cv[1]); // one earlier sample: held at frame 0's value
        Assert.Equal(new Vec3(3, 0, 0), cv[3]);
        Assert.Equal(new Vec3(4, 0, 0), cv[4]);
    }

    [Fact]
    public void Offline_References_LeaveEdgeGapsMissing()
    {
        var input = new[] { Vec3.Missing, new Vec3(1, 1, 1), Vec3.Missing, new Vec3(3, 3, 3), new Vec3(5, 5, 5), Vec3.Missing };
        var linear = new Vec3[input.Length];
        var pchip = new Vec3[input.Length];
        LinearInterpolation.Fill(input, linear);
        Pchip.Fill(input, pchip);
        Assert.False(linear[0].IsValid);
        Assert.False(linear[5].IsValid);
        Assert.False(pchip[0].IsValid);
        Assert.False(pchip[5].IsValid);
        Assert.Equal(new Vec3(2, 2, 2), linear[2]);
        Assert.Equal(input[4], pchip[4]);
    }

    [Fact]
    public void Pchip_OnSquares_GivesTheHandComputedValue()
    {
        // Knots at frames 0, 10, 20, 30 with y = 0, 1, 4, 9 (x^2 with x = frame / 10). Secants per frame
        // 0.1, 0.3, 0.5; weighted harmonic slopes at frames 10 and 20: 60 / (30/0.1 + 30/0.3) = 0.15 and
        // 60 / (30/0.3 + 30/0.5) = 0.375. Hermite midpoint of [10, 20]: 0.5 + 0.125*10*0.15 + 2 - 0.125*10*0.375.
        var input = new Vec3[31];
        Array.Fill(input, Vec3.Missing);
        input[0] = new Vec3(0, 0, 0);
        input[10] = new Vec3(1, 0, 0);
        input[20] = new Vec3(4, 0, 0);
        input[30] = new Vec3(9, 0, 0);
        var output = new Vec3[31];
        Pchip.Fill(input, output);
        Assert.Equal(2.21875, output[15].X, 12);
        Assert.Equal(0, output[15].Y, 12);
        Span<double> d = stackalloc double[4];
        Pchip.Slopes([0, 10, 20, 30], [0, 1, 4, 9], d);
        Assert.Equal(0.0, d[0], 12); // three-point end formula ((2h+h)0.1 - h 0.3) / 2h = 0
        Assert.Equal(0.15, d[1], 12);
        Assert.Equal(0.375, d[2], 12);
        Assert.Equal(0.6, d[3], 12); // ((2h+h)0.5 - h 0.3) / 2h
        // Close to the parabola, not on it: PCHIP is not exact for quadratics.
        Assert.InRange(Math.Abs(output[15].X - 2.25), 0.01, 0.05);
    }

    [Fact]
    public void Pchip_OnMonotoneData_IsMonotoneAndDoesNotOvershoot()
    {
        // A step: 0, 0, 0, then 1, 1, 1 with a long gap across the step, and a plateau gap.
        double[] knots = [0, 0, 0, 1, 1, 1];
        int[] frames = [0, 5, 10, 40, 45, 50];
        var input = new Vec3[51];
        Array.Fill(input, Vec3.Missing);
        for (var k = 0; k < knots.Length; k++)
        {
            input[frames[k]] = new Vec3(knots[k], -knots[k], 2 * knots[k]);
        }
        var output = new Vec3[51];
        Pchip.Fill(input, output);
        for (var i = 1; i < output.Length; i++)
        {
            Assert.True(output[i].X >= output[i - 1].X - 1e-15, $"x decreases at {i}");
            Assert.True(output[i].Y <= output[i - 1].Y + 1e-15, $"y increases at {i}");
            Assert.InRange(output[i].X, 0.0, 1.0);
            Assert.InRange(output[i].Z, 0.0, 2.0);
        }
        Assert.Equal(0.0, output[7].X, 15); // flat between equal knots
        Assert.Equal(0.5, output[25].X, 12); // symmetric step: midpoint at one half
    }

    [Fact]
    public void Pchip_AtALocalExtremum_HasZeroSlope_AndStaysWithinTheKnots()
    {
        var input = new Vec3[21];
        Array.Fill(input, Vec3.Missing);
        input[0] = new Vec3(0, 0, 0);
        input[10] = new Vec3(1, 0, 0);
        input[20] = new Vec3(0, 0, 0);
        var output = new Vec3[21];
        Pchip.Fill(input, output);
        for (var i = 0; i <= 20; i++)
        {
            Assert.InRange(output[i].X, 0.0, 1.0);
        }
        Assert.True(output[9].X < 1 && output[11].X < 1);
        Assert.Equal(output[9].X, output[11].X, 12);
    }

    [Fact]
    public void Fill_WithMismatchedLengths_Throws()
    {
        Assert.Throws<ArgumentException>(() => Pchip.Fill(new Vec3[3], new Vec3[2]));
        Assert.Throws<ArgumentException>(() => HoldLast.Fill(new Vec3[3], new Vec3[4]));
    }
}
