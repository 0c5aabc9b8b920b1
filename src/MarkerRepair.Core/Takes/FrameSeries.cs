using System.Collections;

namespace MarkerRepair.Core.Takes;

/// <summary>
/// One value per frame, stored in blocks of <see cref="BlockFrames"/> frames that are allocated on their first write (or
/// made ahead of it by <see cref="Prepare"/>): a block never written nor prepared reads as the series' missing value and
/// costs no memory. A repair's output holds a rigid-body
/// and a bone track per segment name its online model ever used, and some names live for a part of the take only (the
/// early models' groupings: 22 names for the 13 segments of <c>markerrepair bench replay</c>'s one-hour take). Stored
/// whole, those tracks filled 1.1 GB, and memory touched for the first time is slow (about 2.5 ms per MB on the
/// project's 2-core machine, a page fault per 4 KB): blocks took 0.4 GB of it away. Not thread-safe for writes, except
/// <see cref="Prepare"/>, which another thread may call while one writes (a block is published whole, once).
/// </summary>
/// <typeparam name="T">The value type.</typeparam>
public sealed class FrameSeries<T> : IReadOnlyList<T>
    where T : struct
{
    /// <summary>Frames per block (4096: 96 KB of positions).</summary>
    public const int BlockFrames = 1 << BlockShift;

    private const int BlockShift = 12;
    private const int BlockMask = BlockFrames - 1;

    private readonly T[]?[] _blocks;

    /// <summary>Creates a series of <paramref name="length"/> frames, every one <paramref name="missing"/>.</summary>
    public FrameSeries(int length, T missing)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(length);
        Length = length;
        Missing = missing;
        _blocks = new T[]?[(length + BlockMask) >> BlockShift];
    }

    /// <summary>Number of frames.</summary>
    public int Length { get; }

    /// <inheritdoc/>
    public int Count => Length;

    /// <summary>The value of a frame never written.</summary>
    public T Missing { get; }

    /// <summary>Blocks allocated so far (each <see cref="BlockFrames"/> frames).</summary>
    public int AllocatedBlocks
    {
        get
        {
            var n = 0;
            foreach (var b in _blocks)
            {
                n += b is null ? 0 : 1;
            }
            return n;
        }
    }

    /// <summary>The value of frame <paramref name="frame"/> (index from 0).</summary>
    public T this[int frame]
    {
        get
        {
            CheckFrame(frame);
            var block = Volatile.Read(ref _blocks[frame >> BlockShift]);
            return block is null ? Missing : block[frame & BlockMask];
        }
        set
        {
            CheckFrame(frame);
            var index = frame >> BlockShift;
            var block = Volatile.Read(ref _blocks[index]) ?? Publish(index);
            block[frame & BlockMask] = value;
        }
    }

    /// <summary>
    /// Allocates the block that holds frame <paramref name="frame"/> (every value missing) unless it exists, so that the
    /// first write there finds its memory already touched. Safe to call from another thread than the writer's: a
    /// repair's recorder has the next blocks made on the second core while the session runs on the first.
    /// </summary>
    public void Prepare(int frame)
    {
        CheckFrame(frame);
        var index = frame >> BlockShift;
        if (Volatile.Read(ref _blocks[index]) is null)
        {
            Publish(index);
        }
    }

    /// <summary>Copies the first <paramref name="frames"/> frames into <paramref name="target"/>: afterwards they read there
    /// as they read here (blocks never allocated here stay unallocated there, or are reset to missing if there they were;
    /// a block prepared here but never written is copied as it is, every value missing).</summary>
    public void CopyTo(FrameSeries<T> target, int frames)
    {
        ArgumentNullException.ThrowIfNull(target);
        if ((uint)frames > (uint)Length || frames > target.Length)
        {
            throw new ArgumentOutOfRangeException(nameof(frames), frames, $"at most {Math.Min(Length, target.Length)} frames");
        }
        for (var start = 0; start < frames; start += BlockFrames)
        {
            var source = Volatile.Read(ref _blocks[start >> BlockShift]);
            var count = Math.Min(BlockFrames, frames - start);
            if (source is null)
            {
                if (Volatile.Read(ref target._blocks[start >> BlockShift]) is { } stale)
                {
                    Array.Fill(stale, target.Missing, 0, count);
                }
                continue;
            }
            var block = Volatile.Read(ref target._blocks[start >> BlockShift]) ?? target.Publish(start >> BlockShift);
            Array.Copy(source, block, count);
        }
    }

    /// <inheritdoc/>
    public IEnumerator<T> GetEnumerator()
    {
        for (var f = 0; f < Length; f++)
        {
            yield return this[f];
        }
    }

    IEnumerator IEnumerable.GetEnumerator() => GetEnumerator();

    /// <summary>Makes block <paramref name="index"/>, filled with the missing value, and publishes it; if another thread
    /// published one first, that one is kept and returned.</summary>
    private T[] Publish(int index)
    {
        var block = new T[BlockFrames];
        Array.Fill(block, Missing);
        return Interlocked.CompareExchange(ref _blocks[index], block, null) ?? block;
    }

    private void CheckFrame(int frame)
    {
        if ((uint)frame >= (uint)Length)
        {
            throw new ArgumentOutOfRangeException(nameof(frame), frame, $"the series has {Length} frames");
        }
    }
}
