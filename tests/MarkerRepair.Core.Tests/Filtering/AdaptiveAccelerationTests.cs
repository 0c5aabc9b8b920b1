using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class AdaptiveAccelerationTests
{
    private const double Initial = 100.0; // (10 m/s^2)^2
    private const double Floor = 1.0;

    [Fact]
    public void Observe_AFastSample_RaisesTheVarianceWithinAFrameOrTwo()
    {
        var a = new AdaptiveAcceleration(1, Initial, Floor, 1.0, 2.5e-7, enabled: true);
        var fast = new Vec3(300, 300, 300); // 300 m/s^2 per axis
        a.Observe(0, fast, 0.08 * 0.08, a.ReleaseWeight(0.02));
        a.Observe(0, fast, 0.08 * 0.08, a.ReleaseWeight(0.02));
        Assert.True(a.Variance(0) > 0.7 * 300 * 300, $"{a.Variance(0)}");
    }

    [Fact]
    public void ResetAtLeast_KeepsALargerVariance_AndRaisesASmallerOneToTheInitial()
    {
        var a = new AdaptiveAcceleration(2, Initial, Floor, 1.0, 2.5e-7, enabled: true);
        var fast = new Vec3(300, 300, 300);
        a.Observe(0, fast, 0.08 * 0.08, a.ReleaseWeight(0.02));
        var shown = a.Variance(0);
        Assert.True(shown > Initial);
        a.ResetAtLeast(0);
        Assert.Equal(shown, a.Variance(0));
        a.Reset(0);
        Assert.Equal(Initial, a.Variance(0));

        // A slow marker relaxed towards the floor comes back up to the initial value.
        for (var k = 0; k < 500; k++)
        {
            a.Observe(1, Vec3.Zero, 0.08 * 0.08, a.ReleaseWeight(0.02));
        }
        Assert.True(a.Variance(1) < Initial);
        a.ResetAtLeast(1);
        Assert.Equal(Initial, a.Variance(1));
    }
}
