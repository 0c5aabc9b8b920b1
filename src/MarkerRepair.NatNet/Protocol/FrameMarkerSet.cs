namespace MarkerRepair.NatNet.Protocol;

/// <summary>A marker set in a frame: its name and the range of its positions in <see cref="FrameOfData.MarkerSetMarkers"/>.</summary>
/// <param name="Name">The marker set name (e.g. "Derrick" or "all"). Reused across frames while unchanged, so decoding does not allocate.</param>
/// <param name="FirstMarker">Index of its first position in <see cref="FrameOfData.MarkerSetMarkers"/>.</param>
/// <param name="MarkerCount">Number of positions.</param>
public readonly record struct FrameMarkerSet(string Name, int FirstMarker, int MarkerCount);
