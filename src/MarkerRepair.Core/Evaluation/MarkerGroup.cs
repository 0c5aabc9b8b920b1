namespace MarkerRepair.Core.Evaluation;

/// <summary>A group of markers moving as one body segment: its name and the marker indices (take order).</summary>
/// <param name="Name">Segment name, e.g. <c>Head</c>, <c>LThigh</c>, <c>cluster3</c>.</param>
/// <param name="Markers">Marker indices in the take, ascending.</param>
public sealed record MarkerGroup(string Name, IReadOnlyList<int> Markers);
