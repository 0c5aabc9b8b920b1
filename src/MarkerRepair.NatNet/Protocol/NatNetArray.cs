using System.Runtime.CompilerServices;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A reusable array for the hot path: <see cref="Count"/> is separate from <see cref="Capacity"/>;
/// <see cref="Clear"/> keeps the storage, and capacity only grows (doubling) when a larger frame arrives.
/// Not thread-safe: owned by one receive or send loop.
/// </summary>
/// <typeparam name="T">The element type (a small struct).</typeparam>
public sealed class NatNetArray<T>
    where T : struct
{
    private T[] _items;

    /// <summary>Creates an empty array with the given initial capacity.</summary>
    public NatNetArray(int initialCapacity = 0)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(initialCapacity);
        _items = initialCapacity == 0 ? [] : new T[initialCapacity];
    }

    /// <summary>Number of elements in use.</summary>
    public int Count { get; private set; }

    /// <summary>Allocated storage; never shrinks.</summary>
    public int Capacity => _items.Length;

    /// <summary>The element at <paramref name="index"/> (0 to <see cref="Count"/> - 1), by reference.</summary>
    public ref T this[int index]
    {
        get
        {
            if ((uint)index >= (uint)Count)
            {
                ThrowIndex(index);
            }
            return ref _items[index];
        }
    }

    /// <summary>The elements in use.</summary>
    public Span<T> AsSpan() => _items.AsSpan(0, Count);

    /// <summary>A range of the elements in use.</summary>
    public Span<T> AsSpan(int start, int length)
    {
        if ((uint)start > (uint)Count || (uint)length > (uint)(Count - start))
        {
            ThrowRange(start, length);
        }
        return _items.AsSpan(start, length);
    }

    /// <summary>Sets <see cref="Count"/> to zero; the storage is kept.</summary>
    public void Clear() => Count = 0;

    /// <summary>Appends one element (grows the storage when full).</summary>
    public void Add(in T item)
    {
        if (Count == _items.Length)
        {
            Grow(Count + 1);
        }
        _items[Count++] = item;
    }

    /// <summary>Appends elements.</summary>
    public void AddRange(ReadOnlySpan<T> items)
    {
        items.CopyTo(Append(items.Length));
    }

    /// <summary>Appends <paramref name="count"/> slots and returns them (their content is stale: overwrite every one).</summary>
    public Span<T> Append(int count)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(count);
        var needed = Count + count;
        if (needed > _items.Length)
        {
            Grow(needed);
        }
        var span = _items.AsSpan(Count, count);
        Count = needed;
        return span;
    }

    /// <summary>Makes sure at least <paramref name="capacity"/> elements fit without growing.</summary>
    public void EnsureCapacity(int capacity)
    {
        if (capacity > _items.Length)
        {
            Grow(capacity);
        }
    }

    /// <summary>Copies the elements of <paramref name="source"/> into this array (no allocation once capacity suffices).</summary>
    public void CopyFrom(NatNetArray<T> source)
    {
        ArgumentNullException.ThrowIfNull(source);
        Count = 0;
        AddRange(source.AsSpan());
    }

    /// <summary>The stale value of a slot at or beyond <see cref="Count"/> (used to reuse cached names); default when never written.</summary>
    internal T PeekSlot(int index) => (uint)index < (uint)_items.Length ? _items[index] : default;

    private void Grow(int needed)
    {
        var size = Math.Max(Math.Max(4, needed), _items.Length * 2);
        Array.Resize(ref _items, size);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void ThrowIndex(int index) =>
        throw new ArgumentOutOfRangeException(nameof(index), index, $"index must be below Count ({Count})");

    [MethodImpl(MethodImplOptions.NoInlining)]
    private void ThrowRange(int start, int length) =>
        throw new ArgumentOutOfRangeException(nameof(start), $"range {start}+{length} is outside Count ({Count})");
}
