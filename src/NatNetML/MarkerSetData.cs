namespace NatNetML;

/// <summary>A marker set in a frame: its name and marker positions (the first <see cref="nMarkers"/> of <see cref="Markers"/>).</summary>
public sealed class MarkerSetData
{
    /// <summary>The marker set name (an asset name, or "all").</summary>
    public string MarkerSetName { get; set; } = string.Empty;

    /// <summary>Number of markers in use.</summary>
    public int nMarkers { get; set; }

    /// <summary>The markers (the array may be longer than <see cref="nMarkers"/>).</summary>
    public Marker[] Markers { get; set; } = [];
}
