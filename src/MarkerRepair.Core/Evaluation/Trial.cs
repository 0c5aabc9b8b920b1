using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation;

/// <summary>One corruption placed by the evaluator: the markers hidden (gap scenarios), displaced by
/// <paramref name="OffsetMetres"/> (spike) or exchanged (swap: two markers) over
/// <c>[Start, Start + Length)</c> frame indices.</summary>
internal readonly record struct Trial(int Start, int Length, int[] Markers, Vec3 OffsetMetres)
{
    public int End => Start + Length;
}
