namespace MarkerRepair.NatNet.Transport.Recording;

/// <summary>One packet of a raw recording.</summary>
/// <param name="Ticks">Receive time, ticks since the recording started (see <see cref="RawRecordingReader.TickFrequency"/>).</param>
/// <param name="Packet">The UDP payload exactly as received. Owned by the reader and valid only until its next read.</param>
/// <param name="FileOffset">Byte offset of the record in the file.</param>
public readonly record struct RawRecord(long Ticks, ReadOnlyMemory<byte> Packet, long FileOffset);
