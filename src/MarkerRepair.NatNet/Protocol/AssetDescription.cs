namespace MarkerRepair.NatNet.Protocol;

/// <summary>An asset description (4.1+): name, type, id, rigid bodies and markers.</summary>
/// <param name="Name">Asset name.</param>
/// <param name="AssetType">Asset type code.</param>
/// <param name="Id">Asset id.</param>
/// <param name="RigidBodies">Rigid-body descriptions (in the version's rigid-body layout).</param>
/// <param name="Markers">Marker descriptions.</param>
public sealed record AssetDescription(string Name, int AssetType, int Id, IReadOnlyList<RigidBodyDescription> RigidBodies, IReadOnlyList<AssetMarkerDescription> Markers)
    : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.Asset;
}
