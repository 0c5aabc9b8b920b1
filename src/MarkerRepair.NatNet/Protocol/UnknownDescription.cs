namespace MarkerRepair.NatNet.Protocol;

/// <summary>A 4.1+ description of a type this codec does not know, kept as raw bytes (its byte count makes it skippable).</summary>
/// <param name="TypeCode">The type tag.</param>
/// <param name="Data">The description's bytes.</param>
public sealed record UnknownDescription(int TypeCode, ReadOnlyMemory<byte> Data) : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => (DataDescriptionType)TypeCode;
}
