using MarkerRepair.NatNet.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>The hot path allocates nothing in steady state.</summary>
public sealed class AllocationTests
{
    public static TheoryData<string> Versions => SampleFrames.VersionTheory();

    [Fact]
    public void DecodeAndEncode_BenchmarkFrame41_AllocatesZeroBytesAfterWarmUp()
    {
        var source = SampleFrames.Benchmark41();
        Assert.Equal(50, source.LabeledMarkers.Count);
        Assert.Equal(13, source.RigidBodies.Count);
        Assert.Equal(21, Assert.Single(source.Skeletons.AsSpan().ToArray()).BoneCount);
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var output = new byte[NatNetLimits.MaxPacketBytes];
        var written = source.TryWrite(buffer, NatNetVersion.V4_1);
        Assert.True(written.IsSuccess);
        var frame = new FrameOfData();

        var bytes = Measure(() =>
        {
            NatNetPacket.TryRead(buffer.AsSpan(0, written.BytesWritten), out var packet);
            FrameOfData.TryRead(packet.Payload, NatNetVersion.V4_1, frame, out _);
            frame.FrameNumber++;
            frame.TryWrite(output, NatNetVersion.V4_1);
        });

        Assert.Equal(0, bytes);
        FrameAssert.Equal(source, Decode(buffer.AsSpan(0, written.BytesWritten), NatNetVersion.V4_1));
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void DecodeAndEncode_RichFrame_AllocatesZeroBytesAfterWarmUp(string version)
    {
        var v = NatNetVersion.Parse(version);
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var written = SampleFrames.Rich(v, markers: 30, rigidBodies: 5, bones: 21).TryWrite(buffer, v);
        Assert.True(written.IsSuccess);
        var frame = new FrameOfData();
        var copy = new FrameOfData();
        var output = new byte[NatNetLimits.MaxPacketBytes];

        var bytes = Measure(() =>
        {
            FrameOfData.TryRead(buffer.AsSpan(4, written.BytesWritten - 4), v, frame, out _);
            copy.CopyFrom(frame);
            copy.TryWrite(output, v);
        });

        Assert.Equal(0, bytes);
    }

    [Fact]
    public void Dispatch_FrameWithStructHandler_AllocatesZeroBytes()
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var written = SampleFrames.Benchmark41().TryWrite(buffer, NatNetVersion.V4_1);
        var frame = new FrameOfData();
        var handler = new CountingHandler();

        var bytes = Measure(() => NatNetDispatcher.Dispatch(buffer.AsSpan(0, written.BytesWritten), NatNetVersion.V4_1, frame, ref handler));

        Assert.Equal(0, bytes);
        Assert.True(handler.Frames > 1000);
    }

    private static FrameOfData Decode(ReadOnlySpan<byte> packet, NatNetVersion v)
    {
        var f = new FrameOfData();
        NatNetPacket.TryRead(packet, out var p);
        Assert.True(FrameOfData.TryRead(p.Payload, v, f, out _).IsSuccess);
        return f;
    }

    /// <summary>The least bytes 5000 calls of <paramref name="action"/> allocate, over 3 runs after 200 warm-up calls and 4 warm-up runs.</summary>
    private static long Measure(Action action)
    {
        for (var i = 0; i < 200; i++)
        {
            action();
        }
        return AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 5000; i++)
            {
                action();
            }
        });
    }

    internal struct CountingHandler : INatNetMessageHandler
    {
        public int Frames;
        public int Others;

        public void OnFrameOfData(FrameOfData frame) => Frames++;

        public void OnModelDefinitions(ModelDefinitionsMessage message) => Others++;

        public void OnServerInfo(ServerInfoMessage message) => Others++;

        public void OnConnect(ConnectMessage message) => Others++;

        public void OnDiscovery(DiscoveryMessage message) => Others++;

        public void OnRequest(RequestMessage message) => Others++;

        public void OnResponse(ResponseMessage message) => Others++;

        public void OnMessageString(MessageStringMessage message) => Others++;

        public void OnEchoRequest(EchoRequestMessage message) => Others++;

        public void OnEchoResponse(EchoResponseMessage message) => Others++;

        public void OnEmpty(EmptyMessage message) => Others++;
    }
}
