using System.Globalization;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>The outcome of a write: status, bytes written (the whole packet, header included) and the failing field.</summary>
/// <param name="Status">Ok or why the write failed.</param>
/// <param name="BytesWritten">Bytes of the packet (header plus payload) on success; 0 on failure.</param>
/// <param name="Field">The field being written when it failed; null on success.</param>
public readonly record struct NatNetWriteResult(NatNetWriteStatus Status, int BytesWritten, string? Field)
{
    /// <summary>True when the packet was written.</summary>
    public bool IsSuccess => Status == NatNetWriteStatus.Ok;

    /// <summary>A human-readable description.</summary>
    public override string ToString() => IsSuccess
        ? string.Create(CultureInfo.InvariantCulture, $"Ok ({BytesWritten} bytes)")
        : string.Create(CultureInfo.InvariantCulture, $"{Status} ({Field})");
}
