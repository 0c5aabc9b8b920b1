using System.Numerics;

namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>
/// A preallocated log-linear histogram of durations (HDR-style: 64 linear sub-buckets per power of
/// two, so every value is kept within 1.6 % of its size; 1 ns resolution below 128 ns; values above
/// about 18 minutes go to the last bucket). <see cref="Record"/> allocates nothing and is safe to call
/// from one writer thread while other threads read summaries (counts use interlocked operations).
/// </summary>
public sealed class LatencyHistogram
{
    private const int LinearBuckets = 128;
    private const int SubBuckets = 64;
    private const int MaxShift = 34;
    private const int BucketCount = LinearBuckets + MaxShift * SubBuckets;

    private readonly long[] _counts = new long[BucketCount];
    private readonly double _nanosPerTick;
    private long _count;
    private long _sumNanos;
    private long _maxNanos;
    private long _minNanos = long.MaxValue;

    /// <summary>Creates a histogram of durations given in ticks of <paramref name="ticksPerSecond"/>
    /// (e.g. <see cref="System.Diagnostics.Stopwatch.Frequency"/>).</summary>
    public LatencyHistogram(long ticksPerSecond)
    {
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(ticksPerSecond);
        TicksPerSecond = ticksPerSecond;
        _nanosPerTick = 1e9 / ticksPerSecond;
    }

    /// <summary>Ticks per second of the values passed to <see cref="Record"/>.</summary>
    public long TicksPerSecond { get; }

    /// <summary>Number of recorded values.</summary>
    public long Count => Interlocked.Read(ref _count);

    /// <summary>Records one duration in ticks (negative values count as 0).</summary>
    public void Record(long elapsedTicks)
    {
        var nanos = elapsedTicks <= 0 ? 0 : (long)(elapsedTicks * _nanosPerTick);
        Interlocked.Increment(ref _counts[IndexOf(nanos)]);
        Interlocked.Increment(ref _count);
        Interlocked.Add(ref _sumNanos, nanos);
        long seen;
        while (nanos > (seen = Interlocked.Read(ref _maxNanos)) && Interlocked.CompareExchange(ref _maxNanos, nanos, seen) != seen)
        {
        }
        while (nanos < (seen = Interlocked.Read(ref _minNanos)) && Interlocked.CompareExchange(ref _minNanos, nanos, seen) != seen)
        {
        }
    }

    /// <summary>The value at quantile <paramref name="quantile"/> (0..1), in microseconds; 0 when empty.
    /// Reported as the midpoint of the bucket holding it (the exact maximum for quantile 1).</summary>
    public double QuantileMicroseconds(double quantile)
    {
        var total = Count;
        if (total == 0)
        {
            return 0;
        }
        if (quantile >= 1)
        {
            return Interlocked.Read(ref _maxNanos) / 1000.0;
        }
        var rank = Math.Max(1, (long)Math.Ceiling(Math.Clamp(quantile, 0, 1) * total));
        long seen = 0;
        for (var i = 0; i < BucketCount; i++)
        {
            seen += Interlocked.Read(ref _counts[i]);
            if (seen >= rank)
            {
                var (low, high) = BoundsOf(i);
                var mid = (low + high) / 2.0;
                return Math.Min(mid, Interlocked.Read(ref _maxNanos)) / 1000.0;
            }
        }
        return Interlocked.Read(ref _maxNanos) / 1000.0;
    }

    /// <summary>Count, mean, p50, p99, p99.9 and max, microseconds.</summary>
    public LatencySummary Summarize()
    {
        var n = Count;
        return new LatencySummary(
            n,
            n == 0 ? 0 : Interlocked.Read(ref _sumNanos) / 1000.0 / n,
            n == 0 ? 0 : Interlocked.Read(ref _minNanos) / 1000.0,
            QuantileMicroseconds(0.5),
            QuantileMicroseconds(0.99),
            QuantileMicroseconds(0.999),
            n == 0 ? 0 : Interlocked.Read(ref _maxNanos) / 1000.0);
    }

    /// <summary>Forgets every value (not atomic with respect to a concurrent <see cref="Record"/>).</summary>
    public void Reset()
    {
        Array.Clear(_counts);
        Interlocked.Exchange(ref _count, 0);
        Interlocked.Exchange(ref _sumNanos, 0);
        Interlocked.Exchange(ref _maxNanos, 0);
        Interlocked.Exchange(ref _minNanos, long.MaxValue);
    }

    internal static int IndexOf(long nanos)
    {
        if (nanos < LinearBuckets)
        {
            return (int)nanos;
        }
        var msb = 63 - BitOperations.LeadingZeroCount((ulong)nanos);
        var shift = msb - 6;
        if (shift > MaxShift)
        {
            return BucketCount - 1;
        }
        var mantissa = (int)(nanos >> shift);
        return LinearBuckets + (shift - 1) * SubBuckets + (mantissa - SubBuckets);
    }

    internal static (long Low, long High) BoundsOf(int index)
    {
        if (index < LinearBuckets)
        {
            return (index, index);
        }
        var shift = (index - LinearBuckets) / SubBuckets + 1;
        var mantissa = (index - LinearBuckets) % SubBuckets + SubBuckets;
        return ((long)mantissa << shift, ((long)(mantissa + 1) << shift) - 1);
    }
}
