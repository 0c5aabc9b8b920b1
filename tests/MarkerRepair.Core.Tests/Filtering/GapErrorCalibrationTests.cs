using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class GapErrorCalibrationTests
{
    private const double Dt = 0.02;
    private const double Tau = 0.5;
    private const double AccelerationVariance = 4.0;
    private const double R = 1e-6;

    private static MarkerKalmanFilter Start()
    {
        var f = new MarkerKalmanFilter();
        f.Initialize(new Vec3(0.1, 0.2, 0.3), new Vec3(1, 0, 0), 1e-6, 0, 1e-4);
        return f;
    }

    /// <summary>The shadow's prediction after <paramref name="steps"/> frames, computed here independently.</summary>
    private static MarkerKalmanFilter Expected(int steps, Vec3 meanVelocity, double velocityVariance)
    {
        var f = Start();
        var previous = 1.0;
        for (var k = 0; k < steps; k++)
        {
            var step = AxisTransition.Coasting(Dt, previous - 1.0, Tau, 1.0)
                .WithAccelerationVariance(AccelerationVariance)
                .WithVelocityUncertainty(velocityVariance);
            f.Predict(step, meanVelocity);
            previous += Dt;
        }
        return f;
    }

    private static void Run(GapErrorCalibration c, int steps, Vec3 meanVelocity, double velocityVariance)
    {
        var f = Start();
        c.Restart(0, 100, 1.0, f, meanVelocity, velocityVariance);
        var previous = 1.0;
        for (var k = 1; k <= steps; k++)
        {
            c.Predict(0, 100 + k, Dt, previous, Tau, AccelerationVariance);
            previous += Dt;
        }
    }

    [Theory]
    [InlineData(0, -1)]
    [InlineData(1, -1)]
    [InlineData(2, 0)]
    [InlineData(3, 0)]
    [InlineData(4, 1)]
    [InlineData(7, 1)]
    [InlineData(8, 2)]
    [InlineData(12, 2)]
    [InlineData(500, 2)]
    public void BucketOf_GroupsGapAges(long ahead, int bucket) => Assert.Equal(bucket, GapErrorCalibration.BucketOf(ahead));

    [Fact]
    public void Observe_OneSample_ScaleIsTheNormalisedError_OfTheCoastingPrediction()
    {
        var mean = new Vec3(0.5, 0, 0);
        var c = new GapErrorCalibration(1);
        Run(c, 5, mean, 0.01);
        var expected = Expected(5, mean, 0.01);
        var z = expected.Position + new Vec3(0.03, -0.04, 0.0); // 50 mm off
        c.Observe(0, 105, z, R);
        var nis = 0.05 * 0.05 / (3 * (expected.P00 + R));
        Assert.True(nis > 1);
        Assert.Equal(Math.Sqrt(nis), c.Scale(0, 5), 9);
        Assert.Equal(Math.Sqrt(nis), c.Scale(0, 40), 9); // past the cycle: the last bucket
        Assert.Equal(1.0, c.Scale(0, 3)); // nothing seen 2-3 frames ahead
        Assert.Equal(1.0, c.Scale(0, 1));
    }

    [Fact]
    public void Observe_ExactPredictions_ScaleStaysOne_AndSmallErrorsDoNotShrinkIt()
    {
        var c = new GapErrorCalibration(1);
        for (var cycle = 0; cycle < 5; cycle++)
        {
            Run(c, 8, Vec3.Zero, 0);
            c.Observe(0, 108, Expected(8, Vec3.Zero, 0).Position, R);
        }
        Assert.Equal(1.0, c.Scale(0, 8));
    }

    [Fact]
    public void Scale_IsTheWorstOfTheBucketsUpToTheGapAge()
    {
        var c = new GapErrorCalibration(1);
        Run(c, 2, Vec3.Zero, 0);
        var early = Expected(2, Vec3.Zero, 0);
        c.Observe(0, 102, early.Position + new Vec3(0.1, 0, 0), R);
        var earlyScale = Math.Sqrt(0.01 / (3 * (early.P00 + R)));
        Assert.Equal(earlyScale, c.Scale(0, 2), 9);
        Assert.Equal(earlyScale, c.Scale(0, 10), 9); // the later buckets have seen nothing worse
    }

    [Fact]
    public void Predict_PastTheCycle_StopsTheShadow_AndLaterMeasurementsAreIgnored()
    {
        var c = new GapErrorCalibration(1);
        Run(c, GapErrorCalibration.CycleFrames + 1, Vec3.Zero, 0);
        Assert.True(c.Due(0, 100 + GapErrorCalibration.CycleFrames + 1));
        c.Observe(0, 100 + GapErrorCalibration.CycleFrames + 1, new Vec3(5, 5, 5), R);
        Assert.Equal(1.0, c.Scale(0, 10));
        Assert.False(new GapErrorCalibration(1).Scale(0, 10) > 1.0);
    }

    [Fact]
    public void Due_OnlyOnceTheCycleHasRun()
    {
        var c = new GapErrorCalibration(1);
        Assert.True(c.Due(0, 0));
        c.Restart(0, 10, 0.0, Start(), Vec3.Zero, 0);
        Assert.False(c.Due(0, 10 + GapErrorCalibration.CycleFrames - 1));
        Assert.True(c.Due(0, 10 + GapErrorCalibration.CycleFrames));
        c.Stop(0);
        Assert.True(c.Due(0, 11));
    }

    [Fact]
    public void TakeTurn_RestartsPerFrame_MarkersInTurn_WrappingRound()
    {
        var c = new GapErrorCalibration(4, restartsPerFrame: 2);
        var taken = new List<string>();
        for (var frame = 0; frame < 4; frame++)
        {
            c.BeginFrame();
            var row = new List<int>();
            for (var i = 0; i < 4; i++)
            {
                // Marker 2 is never measured (never asks).
                if (i != 2 && c.TakeTurn(i))
                {
                    row.Add(i);
                }
            }
            taken.Add(string.Join(",", row));
        }
        // Frame 0: 0,1 (turns used up). Frame 1: 3 only (turn left: wraps). Frame 2: 0,1. Frame 3: 3.
        Assert.Equal(["0,1", "3", "0,1", "3"], taken);
    }
}
