using FsCheck.Xunit;
using MarkerRepair.NatNet.Transport.Relay;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Transport;

public sealed class LatencyHistogramTests
{
    [Property(MaxTest = 2000)]
    public bool IndexOf_BucketContainsValue_WithinOnePointSixPercent(long raw)
    {
        var nanos = Math.Abs(raw % 1_000_000_000_000L);
        var (low, high) = LatencyHistogram.BoundsOf(LatencyHistogram.IndexOf(nanos));
        return low <= nanos && nanos <= high && (high - low) <= Math.Max(0, nanos * 0.016);
    }

    [Fact]
    public void Quantiles_OfUniformMicroseconds_AreWithinBucketPrecision()
    {
        // 1 tick = 1 ns; values 1..10000 us.
        var h = new LatencyHistogram(1_000_000_000);
        for (var us = 1; us <= 10_000; us++)
        {
            h.Record(us * 1000L);
        }
        var s = h.Summarize();
        Assert.Equal(10_000, s.Count);
        Assert.InRange(s.P50Microseconds, 5000 * 0.984, 5000 * 1.016);
        Assert.InRange(s.P99Microseconds, 9900 * 0.984, 9900 * 1.016);
        Assert.Equal(10_000, s.MaxMicroseconds, 6);
        Assert.Equal(1, s.MinMicroseconds, 6);
        Assert.Equal(5000.5, s.MeanMicroseconds, 3);
    }

    [Fact]
    public void Record_ConvertsTicksOfTheGivenFrequency()
    {
        var h = new LatencyHistogram(10_000_000); // 100 ns ticks
        h.Record(25); // 2.5 us
        Assert.Equal(2.5, h.Summarize().MaxMicroseconds, 6);
        h.Reset();
        Assert.Equal(0, h.Count);
        Assert.Equal(0, h.QuantileMicroseconds(0.5));
    }

    [Fact]
    public void Record_AllocatesNothing()
    {
        var h = new LatencyHistogram(1_000_000_000);
        h.Record(1);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 100_000; i++)
            {
                h.Record(i * 37L);
            }
        });
        Assert.Equal(0, allocated);
    }
}
