namespace MarkerRepair.Core.Model;

/// <summary>A named group of markers (by label) that move as one rigid segment.</summary>
/// <param name="Name">Segment name.</param>
/// <param name="Markers">Marker labels, as in the take.</param>
public sealed record MarkerGroup(string Name, IReadOnlyList<string> Markers);
