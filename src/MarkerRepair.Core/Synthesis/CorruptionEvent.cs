using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// One corruption applied to the synthetic capture. Frames are frame indices (0-based, the synthetic
/// take's first frame number is 0); the event covers <c>[StartFrame, StartFrame + FrameCount)</c>.
/// Immutable.
/// </summary>
/// <param name="Kind">What was done.</param>
/// <param name="StartFrame">First affected frame index.</param>
/// <param name="FrameCount">Number of affected frames (at least 1).</param>
/// <param name="Markers">The marker indices affected (in the truth take's order): one marker, a segment's
/// markers, or the two swapped markers.</param>
/// <param name="Segment">The segment index for <see cref="CorruptionKind.SegmentOcclusion"/>, else -1.</param>
/// <param name="DisplacementMetres">The offset added for <see cref="CorruptionKind.Spike"/> (metres,
/// world axes), else zero.</param>
/// <param name="UnlabeledColumn">For <see cref="CorruptionKind.UnlabeledReturn"/>, the marker index of the
/// extra column in the corrupted take that carries the returning marker; else -1.</param>
/// <param name="ReturnFrame">For <see cref="CorruptionKind.UnlabeledReturn"/>, the frame index from which
/// the unlabeled column carries the marker (until the end of the event); else -1.</param>
public sealed record CorruptionEvent(
    CorruptionKind Kind,
    int StartFrame,
    int FrameCount,
    IReadOnlyList<int> Markers,
    int Segment,
    Vec3 DisplacementMetres,
    int UnlabeledColumn,
    int ReturnFrame)
{
    /// <summary>One past the last affected frame index.</summary>
    public int EndFrame => StartFrame + FrameCount;
}
