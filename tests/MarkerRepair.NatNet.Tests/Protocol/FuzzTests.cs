using System.Buffers.Binary;
using System.Diagnostics;
using MarkerRepair.NatNet.Capture;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>
/// Mutates the real captures (and synthetic 4.x packets) a million times: bit flips, truncations, count
/// overwrites, random bytes, inserted and deleted bytes. Nothing may throw, and allocation stays bounded.
/// </summary>
public sealed class FuzzTests
{
    private const int Inputs = 1_000_000;
    private static readonly int[] Interesting = [0, 1, -1, 2, 3, 255, 256, 0x7FFF, 0xFFFF, 0x10000, int.MaxValue, int.MinValue, 1 << 30, 12, 20, 65503];

    private static List<(byte[] Packet, NatNetVersion Version)> Seeds()
    {
        var seeds = new List<(byte[], NatNetVersion)>();
        foreach (var (file, version) in NatNetCaptures.All)
        {
            seeds.Add((NatNetCaptures.Read(file), version));
        }
        var seen = new HashSet<NatNetMessageId>();
        foreach (var d in UdpCapture.ReadUdpDatagrams(SharedData.File(NatNetCaptures.Traffic)))
        {
            var id = NatNetPacket.Identify(d.Payload.Span)!.Value;
            if (seen.Add(id) || seeds.Count < 40)
            {
                seeds.Add((d.Payload.ToArray(), NatNetVersion.V3_0));
            }
        }
        foreach (var v in SampleFrames.Versions)
        {
            seeds.Add((SampleFrames.Rich(v, markers: 6, rigidBodies: 2, bones: 3).ToPacket(v), v));
            seeds.Add((SampleModelDefs.Rich(v).ToPacket(v), v));
            seeds.Add((new ConnectMessage(new NatNetSender("c", v, v), new NatNetConnectOptions(true, v)).ToPacket(v), v));
        }
        return seeds;
    }

    private static int Mutate(Random rng, byte[] seed, byte[] buffer)
    {
        seed.CopyTo(buffer, 0);
        var length = seed.Length;
        var rounds = rng.Next(4) == 0 ? rng.Next(2, 5) : 1;
        for (var round = 0; round < rounds; round++)
        {
            switch (rng.Next(8))
            {
                case 0:
                    for (int i = 0, n = rng.Next(1, 5); i < n && length > 0; i++)
                    {
                        buffer[rng.Next(length)] ^= (byte)(1 << rng.Next(8));
                    }
                    break;
                case 1:
                    length = rng.Next(length + 1);
                    break;
                case 2:
                    if (length >= 8)
                    {
                        var at = 4 + (4 * rng.Next((length - 4) / 4));
                        if (at + 4 <= length)
                        {
                            BinaryPrimitives.WriteInt32LittleEndian(buffer.AsSpan(at), Interesting[rng.Next(Interesting.Length)]);
                        }
                    }
                    break;
                case 3:
                    if (length >= 8)
                    {
                        var at = rng.Next(4, length - 3);
                        BinaryPrimitives.WriteInt32LittleEndian(buffer.AsSpan(at), rng.Next(3) == 0 ? rng.Next() : Interesting[rng.Next(Interesting.Length)]);
                    }
                    break;
                case 4:
                    length = rng.Next(4, 400);
                    rng.NextBytes(buffer.AsSpan(0, length));
                    BinaryPrimitives.WriteUInt16LittleEndian(buffer, (ushort)(rng.Next(2) == 0 ? rng.Next(15) : rng.Next(200)));
                    break;
                case 5:
                    if (length >= 4)
                    {
                        BinaryPrimitives.WriteUInt16LittleEndian(buffer.AsSpan(2), (ushort)rng.Next(65536));
                    }
                    break;
                case 6:
                    if (length > 5)
                    {
                        var at = rng.Next(4, length);
                        var n = Math.Min(rng.Next(1, 9), length - at);
                        if (rng.Next(2) == 0)
                        {
                            Array.Copy(buffer, at + n, buffer, at, length - at - n);
                            length -= n;
                        }
                        else if (length + n < buffer.Length)
                        {
                            Array.Copy(buffer, at, buffer, at + n, length - at);
                            rng.NextBytes(buffer.AsSpan(at, n));
                            length += n;
                        }
                    }
                    break;
                default:
                    if (length > 8 && length < 2000)
                    {
                        var from = rng.Next(4, length);
                        var n = Math.Min(rng.Next(1, 64), length - from);
                        Array.Copy(buffer, from, buffer, length, n);
                        length += n;
                    }
                    break;
            }
        }
        if (length >= 4 && rng.Next(5) != 0)
        {
            BinaryPrimitives.WriteUInt16LittleEndian(buffer.AsSpan(2), (ushort)(length - 4));
        }
        return length;
    }

    private sealed class Stats
    {
        public int Decoded;
        public int Frames;
        public int Others;
        public long FrameAllocation;
        public long MaxFrameAllocation;
        public long MaxOtherAllocation;
        public int MaxCapacity;
        public string? Failure;
    }

    private static Stats Run(List<(byte[] Packet, NatNetVersion Version)> seeds, int seed, int inputs)
    {
        NatNetVersion[] versions = [.. SampleFrames.Versions, new NatNetVersion(2, 0), new NatNetVersion(2, 1), new NatNetVersion(2, 6), new NatNetVersion(4, 9), default, new NatNetVersion(9, 9)];
        var rng = new Random(seed);
        var buffer = new byte[4096];
        var frame = new FrameOfData();
        var handler = new AllocationTests.CountingHandler();
        var stats = new Stats();
        for (var i = 0; i < inputs; i++)
        {
            var (packet, seedVersion) = seeds[rng.Next(seeds.Count)];
            var length = Mutate(rng, packet, buffer);
            var version = rng.Next(2) == 0 ? seedVersion : versions[rng.Next(versions.Length)];
            var input = buffer.AsSpan(0, length);
            try
            {
                var isFrame = NatNetPacket.Identify(input) == NatNetMessageId.FrameOfData;
                var before = GC.GetAllocatedBytesForCurrentThread();
                var r = NatNetDispatcher.Dispatch(input, version, frame, ref handler);
                if (length >= 4)
                {
                    // the frame reader directly, on whatever the payload is
                    FrameOfData.TryRead(input[4..], version, frame, out _);
                }
                var allocated = GC.GetAllocatedBytesForCurrentThread() - before;
                if (isFrame)
                {
                    stats.FrameAllocation += allocated;
                    stats.MaxFrameAllocation = Math.Max(stats.MaxFrameAllocation, allocated);
                }
                else
                {
                    stats.MaxOtherAllocation = Math.Max(stats.MaxOtherAllocation, allocated);
                }
                if (r.IsSuccess)
                {
                    stats.Decoded++;
                    // whatever decodes must encode again (or report why not) without throwing
                    frame.TryWrite(buffer.AsSpan(0, length), version);
                }
                else if (r.Field is null || r.Offset < 0 || r.Offset > length)
                {
                    stats.Failure ??= $"input {i}: bad result {r}";
                }
            }
            catch (Exception e)
            {
                stats.Failure ??= $"input {i} (version {version}) threw {e.GetType().Name}: {e.Message}\n{Convert.ToHexString(input)}";
            }
        }
        stats.Frames = handler.Frames;
        stats.Others = handler.Others;
        stats.MaxCapacity = Math.Max(frame.LabeledMarkers.Capacity, Math.Max(frame.MarkerSetMarkers.Capacity, frame.ForcePlates.Samples.Capacity));
        return stats;
    }

    [Fact]
    public void Decode_MillionMutatedCaptures_NeverThrowsAndAllocatesBoundedMemory()
    {
        var seeds = Seeds();
        const int workers = 2;
        var results = new Stats[workers];
        var watch = Stopwatch.StartNew();
        Parallel.For(0, workers, w => results[w] = Run(seeds, 20240605 + w, Inputs / workers));
        watch.Stop();

        foreach (var s in results)
        {
            Assert.Null(s.Failure);
            Assert.True(s.Decoded > Inputs / workers / 50, $"only {s.Decoded} inputs decoded: the mutations are too destructive to test much");
            Assert.True(s.Frames > 1000 && s.Others > 1000, $"frames {s.Frames}, others {s.Others}");
            // frames reuse their arrays and names: a mutated frame may allocate a changed name or grow an array, never much
            Assert.True(s.MaxFrameAllocation < 256 * 1024, $"a frame input allocated {s.MaxFrameAllocation} bytes");
            Assert.True(s.FrameAllocation / (double)(Inputs / workers) < 200, $"frames allocated {s.FrameAllocation} bytes in all");
            Assert.True(s.MaxOtherAllocation < 4 * 1024 * 1024, $"an input allocated {s.MaxOtherAllocation} bytes");
            // array capacity stays proportional to the largest input (4 KB here), not to any lying count
            Assert.True(s.MaxCapacity <= 4096, $"capacity grew to {s.MaxCapacity}");
        }
        Assert.True(watch.Elapsed < TimeSpan.FromSeconds(60), $"took {watch.Elapsed}");
    }

    [Fact]
    public void PcapngReader_MutatedCapture_NeverThrows()
    {
        var original = File.ReadAllBytes(SharedData.File(NatNetCaptures.Traffic));
        var rng = new Random(7);
        var copy = new byte[original.Length];
        var datagrams = 0;
        for (var i = 0; i < 300; i++)
        {
            original.CopyTo(copy, 0);
            var length = copy.Length;
            switch (i % 3)
            {
                case 0:
                    for (var k = 0; k < 8; k++)
                    {
                        copy[rng.Next(length)] ^= (byte)(1 << rng.Next(8));
                    }
                    break;
                case 1:
                    length = rng.Next(length);
                    break;
                default:
                    BinaryPrimitives.WriteInt32LittleEndian(copy.AsSpan(rng.Next(length - 4)), Interesting[rng.Next(Interesting.Length)]);
                    break;
            }
            var reader = new PcapngReader(copy.AsMemory(0, length));
            var extractor = new UdpDatagramExtractor();
            while (reader.TryReadNext(out var packet))
            {
                if (extractor.TryExtract(packet, out _))
                {
                    datagrams++;
                }
            }
        }
        Assert.True(datagrams > 1000);
    }
}
