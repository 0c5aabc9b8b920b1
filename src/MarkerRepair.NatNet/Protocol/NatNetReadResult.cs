using System.Globalization;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// The outcome of a read: <see cref="NatNetReadStatus.Ok"/> or the reason, the field that failed
/// (a constant such as <c>FrameOfData.LabeledMarkers.Count</c>, never allocated per read) and the
/// byte offset in the payload where it failed. Readers return this instead of throwing.
/// </summary>
/// <param name="Status">Ok or why the read failed.</param>
/// <param name="Field">The field being read when it failed; null on success.</param>
/// <param name="Offset">Byte offset within the input of the failing field; 0 on success.</param>
public readonly record struct NatNetReadResult(NatNetReadStatus Status, string? Field, int Offset)
{
    /// <summary>The successful result.</summary>
    public static NatNetReadResult Success => default;

    /// <summary>True when the read succeeded.</summary>
    public bool IsSuccess => Status == NatNetReadStatus.Ok;

    /// <summary>A failure result.</summary>
    public static NatNetReadResult Fail(NatNetReadStatus status, string field, int offset) => new(status, field, offset);

    /// <summary>A human-readable description, e.g. "Truncated at byte 120 (FrameOfData.LabeledMarkers[].Position)".</summary>
    public override string ToString() => IsSuccess
        ? "Ok"
        : string.Create(CultureInfo.InvariantCulture, $"{Status} at byte {Offset} ({Field})");
}
