using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class JumpRunTrackerTests
{
    private const double Dt = 1.0 / 120;

    private static JumpRunTracker Tracker() => new(1, 2, 12, 0.01);

    [Fact]
    public void VelocityStep_FromTheAnchor_IsAcceptedAtTheSecondFrame()
    {
        // At rest at the origin until t = 0, then 3 m/s along x: a real fast move.
        var tracker = Tracker();
        var v = new Vec3(3, 0, 0);
        tracker.Start(0, Vec3.Zero, Vec3.Zero, 0, false, Dt, v * Dt);
        var decision = tracker.Add(0, 2 * Dt, v * (2 * Dt), 1.0);
        Assert.Equal(ReacquireDecision.AcceptMotion, decision);
        Assert.Equal(3.0, tracker.RunVelocity(0).X, 1e-9);
    }

    [Fact]
    public void ConstantOffsetSpike_IsRejectedUntilItOutlastsSpikes()
    {
        var tracker = Tracker();
        var v = new Vec3(1, 0, 0);
        var offset = new Vec3(0, 0.05, 0);
        tracker.Start(0, Vec3.Zero, v, 0, false, Dt, v * Dt + offset);
        for (var n = 2; n < 12; n++)
        {
            Assert.Equal(ReacquireDecision.Reject, tracker.Add(0, n * Dt, v * (n * Dt) + offset, 1.0));
        }
        Assert.Equal(ReacquireDecision.AcceptStep, tracker.Add(0, 12 * Dt, v * (12 * Dt) + offset, 1.0));
    }

    [Fact]
    public void IncoherentFlicker_IsNeverAccepted()
    {
        var tracker = Tracker();
        var rng = new Random(1);
        Vec3 Ghost() => new(rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble() - 0.5);
        tracker.Start(0, Vec3.Zero, Vec3.Zero, 0, false, Dt, Ghost());
        for (var n = 2; n < 100; n++)
        {
            Assert.Equal(ReacquireDecision.Reject, tracker.Add(0, n * Dt, Ghost(), 1.0));
        }
    }

    [Fact]
    public void AfterAGap_TwoConsistentMeasurementsAreAccepted()
    {
        var tracker = Tracker();
        var z1 = new Vec3(0.5, 0, 0);
        tracker.Start(0, Vec3.Zero, Vec3.Zero, 0, true, Dt, z1);
        Assert.Equal(ReacquireDecision.AcceptMotion, tracker.Add(0, 2 * Dt, z1 + new Vec3(0.001, 0, 0), 1.0));
    }
}
