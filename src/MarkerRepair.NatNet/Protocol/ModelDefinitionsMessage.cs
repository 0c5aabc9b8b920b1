namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_MODELDEF (5): the data descriptions (marker sets, rigid bodies, skeletons, force plates, devices,
/// cameras, assets). 4.1+ puts each description's byte count after its type. Rare: reading allocates.
/// </summary>
/// <param name="Descriptions">The descriptions in wire order.</param>
public sealed record ModelDefinitionsMessage(IReadOnlyList<DataDescription> Descriptions) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.ModelDef;

    /// <summary>Reads the payload (header already removed) in the layout of <paramref name="version"/>. Never throws on malformed input.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out ModelDefinitionsMessage value, out int consumed) =>
        ModelDefinitionsReader.Read(payload, version, out value, out consumed);

    /// <summary>
    /// Writes the packet in the layout of <paramref name="version"/>. Descriptions the version cannot carry
    /// (skeletons before 2.1, force plates before 2.9, devices before 2.11, cameras before 3.0, assets and
    /// unknown types before 4.1) are left out.
    /// </summary>
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version) =>
        ModelDefinitionsWriter.Write(this, destination, version);

    /// <summary>True when <paramref name="version"/> can carry a description of type <paramref name="type"/>.</summary>
    public static bool IsSupported(DataDescriptionType type, NatNetVersion version) => type switch
    {
        DataDescriptionType.MarkerSet => true,
        DataDescriptionType.RigidBody => true,
        DataDescriptionType.Skeleton => version.IsAtLeast(2, 1),
        DataDescriptionType.ForcePlate => version.IsAtLeast(2, 9),
        DataDescriptionType.Device => version.IsAtLeast(2, 11),
        DataDescriptionType.Camera => version.IsAtLeast(3, 0),
        _ => version.IsAtLeast(4, 1),
    };
}
