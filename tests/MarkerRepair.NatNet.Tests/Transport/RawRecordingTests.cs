using System.Buffers.Binary;
using MarkerRepair.NatNet.Transport.Recording;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Transport;

public sealed class RawRecordingTests
{
    [Fact]
    public void WriteThenRead_ReproducesPacketsAndTicksBitForBit()
    {
        var time = new ManualTimeProvider(frequency: 10_000_000);
        var random = new Random(5);
        var packets = new List<(long Ticks, byte[] Data)>();
        using var stream = new MemoryStream();
        using (var writer = new RawRecordingWriter(stream, ownsStream: false, time, Timeout.InfiniteTimeSpan))
        {
            var start = time.GetTimestamp();
            foreach (var length in new[] { 0, 1, 4, 336, 65_536, 12 })
            {
                var data = new byte[length];
                random.NextBytes(data);
                time.Advance(TimeSpan.FromMilliseconds(4.2));
                writer.Write(data, time.GetTimestamp());
                packets.Add((time.GetTimestamp() - start, data));
            }
            Assert.Equal(6, writer.Records);
        }
        stream.Position = 0;
        using var reader = new RawRecordingReader(stream, ownsStream: false, "mem");
        Assert.Equal(10_000_000, reader.TickFrequency);
        Assert.Equal(1u, reader.FormatVersion);
        var offset = (long)RawRecordingFormat.HeaderBytes;
        foreach (var (ticks, data) in packets)
        {
            Assert.True(reader.TryReadNext(out var record));
            Assert.Equal(ticks, record.Ticks);
            Assert.Equal(offset, record.FileOffset);
            Assert.True(record.Packet.Span.SequenceEqual(data));
            offset += RawRecordingFormat.RecordHeaderBytes + data.Length;
        }
        Assert.False(reader.TryReadNext(out _));
        Assert.False(reader.TruncatedTail);
        Assert.Equal(stream.Length, offset);
    }

    [Fact]
    public void Header_HasDocumentedLayout()
    {
        var time = new ManualTimeProvider(frequency: 1000);
        using var stream = new MemoryStream();
        using (var writer = new RawRecordingWriter(stream, ownsStream: false, time, Timeout.InfiniteTimeSpan))
        {
            time.Advance(TimeSpan.FromSeconds(2));
            writer.Write([0xAB, 0xCD], time.GetTimestamp());
        }
        var bytes = stream.ToArray();
        Assert.Equal("MRNNRAW\u001A"u8.ToArray(), bytes[..8]);
        Assert.Equal(1u, BinaryPrimitives.ReadUInt32LittleEndian(bytes.AsSpan(8)));
        Assert.Equal(32u, BinaryPrimitives.ReadUInt32LittleEndian(bytes.AsSpan(12)));
        Assert.Equal(1000, BinaryPrimitives.ReadInt64LittleEndian(bytes.AsSpan(16)));
        Assert.Equal(2000, BinaryPrimitives.ReadInt64LittleEndian(bytes.AsSpan(32)));
        Assert.Equal(2, BinaryPrimitives.ReadInt32LittleEndian(bytes.AsSpan(40)));
        Assert.Equal(new byte[] { 0xAB, 0xCD }, bytes[44..]);
    }

    [Fact]
    public void Reader_FileCutInsideARecord_StopsThereAndReportsIt()
    {
        using var stream = new MemoryStream();
        using (var writer = new RawRecordingWriter(stream, ownsStream: false, null, Timeout.InfiniteTimeSpan))
        {
            writer.Write(new byte[100], 1);
            writer.Write(new byte[100], 2);
        }
        var cut = new MemoryStream(stream.ToArray()[..^30]);
        using var reader = new RawRecordingReader(cut, ownsStream: true);
        Assert.True(reader.TryReadNext(out _));
        Assert.False(reader.TryReadNext(out _));
        Assert.True(reader.TruncatedTail);
        Assert.Equal(1, reader.RecordsRead);
    }

    [Fact]
    public void Reader_BadMagic_ThrowsNamingFileAndOffset()
    {
        var e = Assert.Throws<InvalidDataException>(() => new RawRecordingReader(new MemoryStream(new byte[64]), true, "take.mrraw"));
        Assert.Contains("take.mrraw", e.Message, StringComparison.Ordinal);
        Assert.Contains("byte offset 0", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Reader_ImpossibleLength_ThrowsWithItsOffset()
    {
        using var stream = new MemoryStream();
        using (var writer = new RawRecordingWriter(stream, ownsStream: false, null, Timeout.InfiniteTimeSpan))
        {
            writer.Write(new byte[3], 1);
        }
        var bytes = stream.ToArray();
        BinaryPrimitives.WriteInt32LittleEndian(bytes.AsSpan(40), 1 << 30);
        using var reader = new RawRecordingReader(new MemoryStream(bytes), true, "x");
        var e = Assert.Throws<InvalidDataException>(() => reader.TryReadNext(out _));
        Assert.Contains("byte offset 40", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Writer_TwoThreads_LoseNoRecord()
    {
        var path = Path.Combine(Path.GetTempPath(), "mr-raw-" + Guid.NewGuid().ToString("N") + ".mrraw");
        try
        {
            using (var writer = new RawRecordingWriter(path, flushInterval: TimeSpan.FromMilliseconds(5)))
            {
                Parallel.For(0, 2, t =>
                {
                    var data = new byte[50];
                    data[0] = (byte)t;
                    for (var i = 0; i < 5000; i++)
                    {
                        BinaryPrimitives.WriteInt32LittleEndian(data.AsSpan(1), i);
                        writer.Write(data, i);
                    }
                });
                Assert.Null(writer.Failure);
            }
            using var reader = new RawRecordingReader(path);
            var next = new int[2];
            while (reader.TryReadNext(out var r))
            {
                var t = r.Packet.Span[0];
                Assert.Equal(next[t]++, BinaryPrimitives.ReadInt32LittleEndian(r.Packet.Span[1..]));
            }
            Assert.Equal(new[] { 5000, 5000 }, next);
        }
        finally
        {
            File.Delete(path);
        }
    }

    [Fact]
    public void Writer_Write_AllocatesNothing()
    {
        using var writer = new RawRecordingWriter(Stream.Null, ownsStream: false, null, Timeout.InfiniteTimeSpan);
        var data = new byte[300];
        // Warm up past tiered compilation, then the least of three measured runs: a stray allocation of the
        // runtime's (a late rejit on a loaded machine; 4 KB once in CI) only ever adds.
        var least = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 10_000; i++)
            {
                writer.Write(data, i);
            }
        });
        Assert.Equal(0, least);
    }
}
