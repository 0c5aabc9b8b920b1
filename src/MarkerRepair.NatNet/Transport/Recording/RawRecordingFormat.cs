namespace MarkerRepair.NatNet.Transport.Recording;

/// <summary>
/// The raw NatNet recording format written by <see cref="RawRecordingWriter"/> (<c>live --record</c>)
/// and read by <see cref="RawRecordingReader"/>. All integers little-endian.
/// <code>
/// header (32 bytes)
///   0   8  magic             "MRNNRAW" followed by 0x1A
///   8   4  uint32 version    1
///  12   4  uint32 headerSize 32 (records start here; later versions may append header fields)
///  16   8  int64  tickFrequency   ticks per second of the record timestamps
///  24   8  int64  startUnixMicros UTC wall clock when tick 0 was taken (microseconds since 1970)
/// records, repeated to the end of the file
///   0   8  int64  ticks     receive time, ticks since the recording started (tickFrequency per second)
///   8   4  int32  length    payload bytes, 0 .. 65,536
///  12   n  bytes            the UDP payload exactly as received (NatNet header included)
/// </code>
/// A file cut short by a crash ends in a partial record; readers report it and stop there.
/// </summary>
public static class RawRecordingFormat
{
    /// <summary>The eight magic bytes at offset 0.</summary>
    public static ReadOnlySpan<byte> Magic => "MRNNRAW\u001A"u8;

    /// <summary>The format version this code writes and reads.</summary>
    public const uint Version = 1;

    /// <summary>Bytes of the version-1 header.</summary>
    public const int HeaderBytes = 32;

    /// <summary>Bytes before each record's payload (ticks + length).</summary>
    public const int RecordHeaderBytes = 12;

    /// <summary>The largest payload a record may hold.</summary>
    public const int MaxPacketBytes = 65_536;
}
