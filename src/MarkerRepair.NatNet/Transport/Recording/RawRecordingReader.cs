using System.Buffers.Binary;
using System.Globalization;

namespace MarkerRepair.NatNet.Transport.Recording;

/// <summary>
/// Reads a <see cref="RawRecordingFormat"/> file record by record, reusing one buffer (no allocation
/// per record). A bad header or an impossible record length throws <see cref="InvalidDataException"/>
/// naming the file and byte offset; a partial last record (a crash while recording) ends the
/// reading and sets <see cref="TruncatedTail"/>. Not thread-safe.
/// </summary>
public sealed class RawRecordingReader : IDisposable
{
    private readonly Stream _stream;
    private readonly bool _ownsStream;
    private readonly string _name;
    private readonly byte[] _buffer = new byte[RawRecordingFormat.MaxPacketBytes];
    private long _offset;

    /// <summary>Opens a recording file.</summary>
    public RawRecordingReader(string path)
        : this(new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.ReadWrite, 1 << 16), ownsStream: true, path)
    {
    }

    /// <summary>Reads a recording from a stream; <paramref name="name"/> is used in error messages.</summary>
    public RawRecordingReader(Stream stream, bool ownsStream, string name = "<stream>")
    {
        ArgumentNullException.ThrowIfNull(stream);
        _stream = stream;
        _ownsStream = ownsStream;
        _name = name;
        Span<byte> header = stackalloc byte[RawRecordingFormat.HeaderBytes];
        var n = ReadFully(header);
        if (n < 16 || !header[..8].SequenceEqual(RawRecordingFormat.Magic))
        {
            throw Bad(0, "not a MarkerRepair raw NatNet recording (bad magic)");
        }
        FormatVersion = BinaryPrimitives.ReadUInt32LittleEndian(header[8..]);
        if (FormatVersion != RawRecordingFormat.Version)
        {
            throw Bad(8, string.Create(CultureInfo.InvariantCulture, $"unsupported recording version {FormatVersion} (this build reads {RawRecordingFormat.Version})"));
        }
        var headerSize = BinaryPrimitives.ReadUInt32LittleEndian(header[12..]);
        if (headerSize < RawRecordingFormat.HeaderBytes || headerSize > 1 << 20 || n < RawRecordingFormat.HeaderBytes)
        {
            throw Bad(12, string.Create(CultureInfo.InvariantCulture, $"bad header size {headerSize}"));
        }
        TickFrequency = BinaryPrimitives.ReadInt64LittleEndian(header[16..]);
        if (TickFrequency <= 0)
        {
            throw Bad(16, string.Create(CultureInfo.InvariantCulture, $"bad tick frequency {TickFrequency}"));
        }
        StartUtc = DateTimeOffset.UnixEpoch.AddTicks(BinaryPrimitives.ReadInt64LittleEndian(header[24..]) * 10);
        _offset = RawRecordingFormat.HeaderBytes;
        for (var skip = headerSize - RawRecordingFormat.HeaderBytes; skip > 0;)
        {
            var chunk = (int)Math.Min(skip, _buffer.Length);
            if (ReadFully(_buffer.AsSpan(0, chunk)) < chunk)
            {
                throw Bad(_offset, "file ends inside the header");
            }
            skip -= (uint)chunk;
            _offset += chunk;
        }
    }

    /// <summary>The file's format version.</summary>
    public uint FormatVersion { get; }

    /// <summary>Ticks per second of <see cref="RawRecord.Ticks"/>.</summary>
    public long TickFrequency { get; }

    /// <summary>Wall clock at tick 0.</summary>
    public DateTimeOffset StartUtc { get; }

    /// <summary>True when the file ended inside a record (that record is not returned).</summary>
    public bool TruncatedTail { get; private set; }

    /// <summary>Records returned so far.</summary>
    public long RecordsRead { get; private set; }

    /// <summary>Converts record ticks to a time since the start of the recording.</summary>
    public TimeSpan ToTimeSpan(long ticks) => TimeSpan.FromSeconds((double)ticks / TickFrequency);

    /// <summary>Reads the next record; false at the end of the file.</summary>
    public bool TryReadNext(out RawRecord record)
    {
        record = default;
        Span<byte> head = stackalloc byte[RawRecordingFormat.RecordHeaderBytes];
        var n = ReadFully(head);
        if (n == 0)
        {
            return false;
        }
        if (n < head.Length)
        {
            TruncatedTail = true;
            return false;
        }
        var ticks = BinaryPrimitives.ReadInt64LittleEndian(head);
        var length = BinaryPrimitives.ReadInt32LittleEndian(head[8..]);
        if (length < 0 || length > RawRecordingFormat.MaxPacketBytes)
        {
            throw Bad(_offset + 8, string.Create(CultureInfo.InvariantCulture, $"record length {length} outside 0..{RawRecordingFormat.MaxPacketBytes}"));
        }
        var got = ReadFully(_buffer.AsSpan(0, length));
        if (got < length)
        {
            TruncatedTail = true;
            return false;
        }
        record = new RawRecord(ticks, new ReadOnlyMemory<byte>(_buffer, 0, length), _offset);
        _offset += RawRecordingFormat.RecordHeaderBytes + length;
        RecordsRead++;
        return true;
    }

    /// <summary>Closes the file.</summary>
    public void Dispose()
    {
        if (_ownsStream)
        {
            _stream.Dispose();
        }
    }

    private int ReadFully(Span<byte> destination)
    {
        var total = 0;
        while (total < destination.Length)
        {
            var n = _stream.Read(destination[total..]);
            if (n == 0)
            {
                break;
            }
            total += n;
        }
        return total;
    }

    private InvalidDataException Bad(long offset, string reason) =>
        new(string.Create(CultureInfo.InvariantCulture, $"{_name}: byte offset {offset}: {reason}"));
}
