namespace MarkerRepair.Core.Pipeline;

/// <summary>A fixed-capacity list of the current frame's events; cleared each frame, never grows.
/// Events past the capacity are counted in <see cref="Dropped"/> instead of allocating.</summary>
internal sealed class RepairEventBuffer
{
    private readonly RepairEvent[] _events;

    public RepairEventBuffer(int capacity) => _events = new RepairEvent[capacity];

    public int Count { get; private set; }

    /// <summary>Events that did not fit, since the session started.</summary>
    public long Dropped { get; private set; }

    public ReadOnlySpan<RepairEvent> Events => _events.AsSpan(0, Count);

    public void Clear() => Count = 0;

    public bool Add(in RepairEvent e)
    {
        if (Count >= _events.Length)
        {
            Dropped++;
            return false;
        }
        _events[Count++] = e;
        return true;
    }
}
