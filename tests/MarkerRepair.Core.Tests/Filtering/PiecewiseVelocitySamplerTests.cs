using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class PiecewiseVelocitySamplerTests
{
    private const double Dt = 0.01;

    [Theory]
    [InlineData(1)]
    [InlineData(4)]
    [InlineData(8)]
    public void TryGetVelocity_UsesTheSampleKFramesBack(int k)
    {
        var s = new PiecewiseVelocitySampler(2, k, 0, Dt);
        for (var f = 0; f < 20; f++)
        {
            var t = f * Dt;
            var z = new Vec3(f * f * 1e-3, 0, 0);
            if (f >= k)
            {
                Assert.True(s.TryGetVelocity(1, t, z, out var v, out var span));
                Assert.Equal(k * Dt, span, 1e-12);
                // (x_t - x_{t-k}) / (k dt) for x = f^2 mm.
                var expected = (f * f - (f - k) * (f - k)) * 1e-3 / (k * Dt);
                Assert.Equal(expected, v.X, 1e-9);
            }
            else
            {
                Assert.False(s.TryGetVelocity(1, t, z, out _, out _));
            }
            s.Push(1, t, z);
            Assert.False(s.TryGetVelocity(0, t, z, out _, out _)); // the other marker has no history
        }
    }

    [Fact]
    public void TryGetVelocity_Disabled_WhenKIsZero()
    {
        var s = new PiecewiseVelocitySampler(1, 0, 0, Dt);
        for (var f = 0; f < 5; f++)
        {
            s.Push(0, f * Dt, Vec3.Zero);
        }
        Assert.False(s.TryGetVelocity(0, 5 * Dt, Vec3.Zero, out _, out _));
    }

    [Fact]
    public void TryGetVelocity_WindowStretchedByGaps_IsNotUsed()
    {
        var s = new PiecewiseVelocitySampler(1, 2, 0, Dt);
        s.Push(0, 0, Vec3.Zero);
        s.Push(0, Dt, Vec3.Zero);
        // Two samples back is 0 s; a window of 2 frames may stretch to 4 frames, not to 10.
        Assert.True(s.TryGetVelocity(0, 4 * Dt, Vec3.Zero, out _, out _));
        Assert.False(s.TryGetVelocity(0, 10 * Dt, Vec3.Zero, out _, out _));
    }

    [Fact]
    public void TryGetAcceleration_OfAParabola_IsExact()
    {
        var s = new PiecewiseVelocitySampler(1, 1, 3, Dt);
        const double a = 9.81;
        Vec3 At(int f) => new(0, 0.5 * a * (f * Dt) * (f * Dt), 0);
        for (var f = 0; f < 6; f++)
        {
            s.Push(0, f * Dt, At(f));
        }
        Assert.True(s.TryGetAcceleration(0, 6 * Dt, At(6), out var acc, out var spans));
        Assert.Equal(a, acc.Y, 1e-9);
        Assert.Equal(0.0, acc.X, 1e-12);
        Assert.Equal(0.25 * (6 * Dt) * (6 * Dt), spans, 1e-12);
    }
}
