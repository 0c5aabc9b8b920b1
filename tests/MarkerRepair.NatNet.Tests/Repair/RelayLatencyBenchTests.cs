using Xunit.Abstractions;
using MarkerRepair.NatNet.Bench;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Repair;
using MarkerRepair.NatNet.Tests.Transport;

namespace MarkerRepair.NatNet.Tests.Repair;

[Collection(LoopbackTestGroup.Name)]
public sealed class RelayLatencyBenchTests(ITestOutputHelper output)
{
    [Fact]
    public void Bench_TwoSecondsAt240Hz_ReceivesEveryFrameOnBothPaths()
    {
        var log = new StringWriter();
        var result = RelayLatencyBench.Run(new RelayBenchOptions { RateHz = 240, Markers = 10, Seconds = 2, WarmupSeconds = 0.5 }, log);
        var text = result.ToText();
        output.WriteLine(log.ToString());
        output.WriteLine(text);

        Assert.Equal(480, result.FramesSent);
        Assert.True(result.RelayFramesReceived > 0);
        Assert.True(result.ForwarderFramesReceived > 0);
        Assert.Equal(0, result.RelayFramesDropped);
        Assert.Equal(0, result.ForwarderFramesDropped);
        Assert.Equal(0, result.RelayFramesDroppedInside);
        Assert.True(result.RelayInProcess.Count > 0);
        Assert.True(result.MarkersRepaired > 0, "the bench's hidden markers were repaired by the relay");
        Assert.Contains("relay p50 ", text, StringComparison.Ordinal);
        Assert.Contains("forwarder p50 ", text, StringComparison.Ordinal);
        Assert.Contains("frames sent 480 received 480 dropped 0", text, StringComparison.Ordinal);
    }

    [Fact]
    public void BenchFrames_FollowTheLayoutTheProcessorReads()
    {
        var source = new BenchFrameSource(120, 240, markersPerActor: 50, occludedFraction: 0.05);
        Assert.Equal(3, source.ActorCount);
        var layout = MarkerLayout.Build(source.Definitions, 0);
        Assert.Equal(120, layout.DefinedCount);
        for (var j = 0; j < 120; j++)
        {
            Assert.True(layout.TryGetSlot(source.IdOf(j), out var slot));
            Assert.Equal(j, slot);
        }
        var frame = new FrameOfData();
        source.Fill(frame, 1000);
        var hidden = 0;
        for (var j = 0; j < 120; j++)
        {
            hidden += source.IsHidden(j, 1000) ? 1 : 0;
        }
        Assert.InRange(hidden, 1, 15);
        Assert.Equal(120 - hidden, frame.LabeledMarkers.Count);
        Assert.Equal(4, frame.MarkerSets.Count);
        Assert.True(frame.TryWrite(new byte[NatNetLimits.MaxPacketBytes], NatNetVersion.V4_1).IsSuccess);
    }

    [Fact]
    public void Options_OutOfRange_NameTheOption()
    {
        var e = Assert.Throws<ArgumentOutOfRangeException>(() => new RelayBenchOptions { RateHz = 0 }.Validate());
        Assert.Contains("--rate", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentOutOfRangeException>(() => new RelayBenchOptions { Markers = 0 }.Validate());
        Assert.Contains("--markers", e.Message, StringComparison.Ordinal);
        var stress = new RelayBenchOptions { Stress = true };
        Assert.Equal(1000, stress.EffectiveRateHz);
        Assert.Equal(300, stress.EffectiveMarkers);
    }
}
