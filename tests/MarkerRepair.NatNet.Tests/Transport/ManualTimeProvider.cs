namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>A clock that moves only when told (timers are not supported: tests using it drive the code by hand).</summary>
internal sealed class ManualTimeProvider : TimeProvider
{
    private long _ticks;

    public ManualTimeProvider(long frequency = 1_000_000, long start = 1_000_000_000)
    {
        TimestampFrequencyValue = frequency;
        _ticks = start;
    }

    private long TimestampFrequencyValue { get; }

    public override long TimestampFrequency => TimestampFrequencyValue;

    public override long GetTimestamp() => Interlocked.Read(ref _ticks);

    public override DateTimeOffset GetUtcNow() => new DateTimeOffset(2026, 1, 2, 3, 4, 5, TimeSpan.Zero).AddSeconds((double)GetTimestamp() / TimestampFrequency);

    public void Advance(TimeSpan by) => Interlocked.Add(ref _ticks, (long)(by.TotalSeconds * TimestampFrequency));

    public override ITimer CreateTimer(TimerCallback callback, object? state, TimeSpan dueTime, TimeSpan period) => new NullTimer();

    private sealed class NullTimer : ITimer
    {
        public bool Change(TimeSpan dueTime, TimeSpan period) => true;

        public void Dispose()
        {
        }

        public ValueTask DisposeAsync() => ValueTask.CompletedTask;
    }
}
