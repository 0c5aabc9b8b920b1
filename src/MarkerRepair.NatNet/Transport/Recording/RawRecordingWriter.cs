using System.Buffers.Binary;

namespace MarkerRepair.NatNet.Transport.Recording;

/// <summary>
/// Appends raw upstream packets with their receive time to a <see cref="RawRecordingFormat"/> file.
/// Thread-safe (one lock; callers may write from several receive threads). <see cref="Write"/> does
/// not allocate; data is buffered and flushed every <c>flushInterval</c> and on <see cref="Dispose"/>.
/// An I/O error (disk full) stops the recording, sets <see cref="Failure"/> and is never thrown out of
/// <see cref="Write"/>, so a receive loop cannot be ended by it.
/// </summary>
public sealed class RawRecordingWriter : IDisposable
{
    private readonly Lock _lock = new();
    private readonly Stream _stream;
    private readonly bool _ownsStream;
    private readonly long _startTimestamp;
    private readonly ITimer? _flushTimer;
    private bool _disposed;
    private long _records;
    private long _bytes;

    /// <summary>Creates (or overwrites) a recording file.</summary>
    /// <param name="path">File to write.</param>
    /// <param name="time">Clock of the receive timestamps passed to <see cref="Write"/> (default system).</param>
    /// <param name="flushInterval">How often buffered records are written to the file (default 1 s).</param>
    public RawRecordingWriter(string path, TimeProvider? time = null, TimeSpan? flushInterval = null)
        : this(new FileStream(path, FileMode.Create, FileAccess.Write, FileShare.Read, 1 << 16, FileOptions.None), ownsStream: true, time, flushInterval)
    {
        Path = path;
    }

    /// <summary>Writes a recording into <paramref name="stream"/>.</summary>
    public RawRecordingWriter(Stream stream, bool ownsStream, TimeProvider? time = null, TimeSpan? flushInterval = null)
    {
        ArgumentNullException.ThrowIfNull(stream);
        var clock = time ?? TimeProvider.System;
        _stream = stream;
        _ownsStream = ownsStream;
        TickFrequency = clock.TimestampFrequency;
        _startTimestamp = clock.GetTimestamp();
        StartUtc = clock.GetUtcNow();
        Span<byte> header = stackalloc byte[RawRecordingFormat.HeaderBytes];
        RawRecordingFormat.Magic.CopyTo(header);
        BinaryPrimitives.WriteUInt32LittleEndian(header[8..], RawRecordingFormat.Version);
        BinaryPrimitives.WriteUInt32LittleEndian(header[12..], RawRecordingFormat.HeaderBytes);
        BinaryPrimitives.WriteInt64LittleEndian(header[16..], TickFrequency);
        BinaryPrimitives.WriteInt64LittleEndian(header[24..], (StartUtc - DateTimeOffset.UnixEpoch).Ticks / 10);
        _stream.Write(header);
        var interval = flushInterval ?? TimeSpan.FromSeconds(1);
        if (interval > TimeSpan.Zero && interval != Timeout.InfiniteTimeSpan)
        {
            _flushTimer = clock.CreateTimer(static s => ((RawRecordingWriter)s!).Flush(), this, interval, interval);
        }
    }

    /// <summary>The file path, when created from a path.</summary>
    public string? Path { get; }

    /// <summary>Ticks per second of the record timestamps.</summary>
    public long TickFrequency { get; }

    /// <summary>Wall clock when the recording started (tick 0).</summary>
    public DateTimeOffset StartUtc { get; }

    /// <summary>Records written so far.</summary>
    public long Records => Interlocked.Read(ref _records);

    /// <summary>Payload bytes written so far.</summary>
    public long PayloadBytes => Interlocked.Read(ref _bytes);

    /// <summary>The I/O error that stopped the recording, or null.</summary>
    public Exception? Failure { get; private set; }

    /// <summary>Appends one packet. Packets longer than <see cref="RawRecordingFormat.MaxPacketBytes"/> are
    /// cut to that length (UDP cannot carry more). Does nothing once disposed or failed.</summary>
    /// <param name="packet">The raw UDP payload.</param>
    /// <param name="receiveTimestamp">Receive time in ticks of the writer's <see cref="TimeProvider"/>.</param>
    public void Write(ReadOnlySpan<byte> packet, long receiveTimestamp)
    {
        if (packet.Length > RawRecordingFormat.MaxPacketBytes)
        {
            packet = packet[..RawRecordingFormat.MaxPacketBytes];
        }
        Span<byte> head = stackalloc byte[RawRecordingFormat.RecordHeaderBytes];
        BinaryPrimitives.WriteInt64LittleEndian(head, receiveTimestamp - _startTimestamp);
        BinaryPrimitives.WriteInt32LittleEndian(head[8..], packet.Length);
        lock (_lock)
        {
            if (_disposed || Failure is not null)
            {
                return;
            }
            try
            {
                _stream.Write(head);
                _stream.Write(packet);
                _records++;
                _bytes += packet.Length;
            }
            catch (Exception e) when (e is IOException or ObjectDisposedException or NotSupportedException or UnauthorizedAccessException)
            {
                Failure = e;
            }
        }
    }

    /// <summary>Writes buffered records to the file (not necessarily to the disk platter).</summary>
    public void Flush()
    {
        lock (_lock)
        {
            if (_disposed || Failure is not null)
            {
                return;
            }
            try
            {
                _stream.Flush();
            }
            catch (Exception e) when (e is IOException or ObjectDisposedException or NotSupportedException or UnauthorizedAccessException)
            {
                Failure = e;
            }
        }
    }

    /// <summary>Flushes and closes the file.</summary>
    public void Dispose()
    {
        _flushTimer?.Dispose();
        lock (_lock)
        {
            if (_disposed)
            {
                return;
            }
            try
            {
                if (Failure is null)
                {
                    _stream.Flush();
                }
            }
            catch (Exception e) when (e is IOException or ObjectDisposedException or NotSupportedException or UnauthorizedAccessException)
            {
                Failure = e;
            }
            finally
            {
                _disposed = true;
                if (_ownsStream)
                {
                    _stream.Dispose();
                }
            }
        }
    }
}
