namespace MarkerRepair.Takes.Io.Text;

/// <summary>
/// How many frames a text reader allocates up front: the header's stated count when the rest of the
/// file can hold that many rows, else an estimate from the bytes left and the first row's length.
/// A correct header means one allocation and no copy; a wrong one costs a copy, never a wrong take.
/// </summary>
internal static class FrameCapacity
{
    private const int NonSeekableInitialFrames = 1 << 16;

    /// <summary>The initial capacity in frames, counting the first row already read.</summary>
    /// <param name="bytesRemaining">Bytes after the first data row, or -1 when unknown.</param>
    /// <param name="minRowBytes">The fewest bytes a further row can take (its delimiters).</param>
    /// <param name="stated">The header's frame count, if any.</param>
    /// <param name="firstRowBytes">Length of the first data row.</param>
    /// <param name="markers">Markers per frame (bounds the take's sample count).</param>
    public static int Initial(long bytesRemaining, int minRowBytes, int? stated, int firstRowBytes, int markers)
    {
        var max = Max(markers);
        long capacity;
        if (bytesRemaining < 0)
        {
            capacity = stated is int s && s > 0 ? Math.Min(s, NonSeekableInitialFrames * 16L) : NonSeekableInitialFrames;
        }
        else
        {
            var bound = 1 + bytesRemaining / Math.Max(1, minRowBytes);
            capacity = stated is int s && s > 0
                ? Math.Min(s, bound)
                : Math.Min(bound, 1 + (long)(bytesRemaining / (firstRowBytes + 1.0) * 1.02) + 16);
        }
        return (int)Math.Clamp(capacity, 1, max);
    }

    /// <summary>The next capacity when <paramref name="count"/> frames are full, or -1 when no larger take is possible.</summary>
    public static int Grow(int count, int markers)
    {
        var max = Max(markers);
        return count >= max ? -1 : (int)Math.Min(max, Math.Max(1024L, count * 2L));
    }

    private static long Max(int markers) => int.MaxValue / Math.Max(1, markers);
}
