using MarkerRepair.NatNet.Transport.Client;

namespace MarkerRepair.NatNet.Tests.Transport;

public sealed class ClockSynchronizerTests
{
    // Local clock 10 MHz, server clock 3,312,787 Hz (the python_natnet capture's frequency), server = local + 1234.5 s.
    private const long LocalHz = 10_000_000;
    private const long ServerHz = 3_312_787;
    private const double OffsetSeconds = 1234.5;

    private static long ServerTicksAt(double localSeconds) => (long)((localSeconds + OffsetSeconds) * ServerHz);

    [Fact]
    public void AddSample_SymmetricDelay_RecoversOffsetExactly()
    {
        var sync = new ClockSynchronizer(LocalHz);
        sync.SetServerFrequency(ServerHz);
        Assert.True(sync.AddSample(100 * LocalHz, ServerTicksAt(100.001), (long)(100.002 * LocalHz)));
        Assert.True(sync.IsSynchronized);
        Assert.Equal(OffsetSeconds, sync.OffsetSeconds, 5);
        Assert.Equal(0.002, sync.RoundTripSeconds, 9);
    }

    [Fact]
    public void AddSample_KeepsTheShortestRoundTrip()
    {
        var sync = new ClockSynchronizer(LocalHz);
        sync.SetServerFrequency(ServerHz);
        // Asymmetric slow pair (server stamp late in a 40 ms trip) would be 19 ms off; the 0.2 ms pair wins.
        sync.AddSample(10 * LocalHz, ServerTicksAt(10.039), (long)(10.040 * LocalHz));
        sync.AddSample(11 * LocalHz, ServerTicksAt(11.0001), (long)(11.0002 * LocalHz));
        sync.AddSample(12 * LocalHz, ServerTicksAt(12.001), (long)(12.030 * LocalHz));
        Assert.Equal(0.0002, sync.RoundTripSeconds, 9);
        Assert.Equal(OffsetSeconds, sync.OffsetSeconds, 4);
        Assert.True(sync.TryServerToLocal((ulong)ServerTicksAt(50.0), out var local));
        Assert.Equal(50.0, (double)local / LocalHz, 4);
    }

    [Fact]
    public void AddSample_WithoutServerFrequencyOrReversedTimes_IsRejected()
    {
        var sync = new ClockSynchronizer(LocalHz);
        Assert.False(sync.AddSample(1, 5, 2));
        sync.SetServerFrequency(ServerHz);
        Assert.False(sync.AddSample(10, 5, 2));
        Assert.False(sync.TryServerToLocal(123, out _));
        Assert.False(sync.IsSynchronized);
    }

    [Fact]
    public void Reset_ForgetsSamples()
    {
        var sync = new ClockSynchronizer(LocalHz);
        sync.SetServerFrequency(ServerHz);
        sync.AddSample(LocalHz, ServerTicksAt(1.0005), LocalHz + 10_000);
        sync.Reset();
        Assert.False(sync.IsSynchronized);
        Assert.True(double.IsNaN(sync.RoundTripSeconds));
    }
}
