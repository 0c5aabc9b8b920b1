namespace MarkerRepair.Core.Model;

/// <summary>The outcome of <see cref="MarkerSegmentation.Segment"/>.</summary>
/// <param name="GroupOfMarker">Per marker of the take its group, or -1 when left out.</param>
/// <param name="GroupCount">Number of groups.</param>
/// <param name="ThresholdMetres">The distance-std cut between "rigid" and "articulated".</param>
/// <param name="MergeHeights">Average-linkage merge heights in merge order, metres.</param>
internal sealed record SegmentationResult(int[] GroupOfMarker, int GroupCount, double ThresholdMetres, double[] MergeHeights);
