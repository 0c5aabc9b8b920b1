namespace MarkerRepair.NatNet.Protocol;

/// <summary>A marker set description: its name and the names of its markers, in frame order.</summary>
/// <param name="Name">Marker set name (e.g. "Derrick", or "all").</param>
/// <param name="MarkerNames">Marker names in the order their positions appear in frames.</param>
public sealed record MarkerSetDescription(string Name, IReadOnlyList<string> MarkerNames) : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.MarkerSet;
}
