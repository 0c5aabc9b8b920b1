namespace NatNetML;

/// <summary>A marker set definition: name and marker names, in frame order.</summary>
public sealed class MarkerSet : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public MarkerSet() => type = (int)DataDescriptorType.eMarkerSetData;

    /// <summary>The set name (an asset name, or "all").</summary>
    public string Name { get; set; } = string.Empty;

    /// <summary>Number of markers.</summary>
    public int nMarkers { get; set; }

    /// <summary>Marker names.</summary>
    public string[] MarkerNames { get; set; } = [];
}
