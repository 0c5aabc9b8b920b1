using System.Net;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Recording;
using MarkerRepair.NatNet.Transport.Relay;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Tests.Transport;

[Collection(LoopbackTestGroup.Name)]
public sealed class RelayLoopbackTests
{
    // Only ever waited on for something that must happen (it returns as soon as it does): generous, for a loaded CI machine.
    private static readonly TimeSpan Patience = TimeSpan.FromSeconds(10);

    /// <summary>Marks every labeled marker model-solved and moves it 1 m up: a visible "repair".</summary>
    private sealed class LiftProcessor : IFrameProcessor
    {
        public int SawDefinitions;

        public void Process(FrameOfData frame, ModelDefinitionsMessage? definitions)
        {
            if (definitions is not null)
            {
                SawDefinitions = 1;
            }
            var markers = frame.LabeledMarkers.AsSpan();
            for (var i = 0; i < markers.Length; i++)
            {
                var m = markers[i];
                markers[i] = m with { Position = m.Position + System.Numerics.Vector3.UnitY, Params = m.Params | LabeledMarkerParams.ModelSolved };
            }
        }
    }

    private sealed class ThrowingProcessor : IFrameProcessor
    {
        public void Process(FrameOfData frame, ModelDefinitionsMessage? definitions)
        {
            if (frame.FrameNumber % 2 == 0)
            {
                throw new InvalidOperationException("even frames fail");
            }
        }
    }

    private static NatNetRelayOptions RelayTo(NatNetServer upstream, IFrameProcessor? processor, string? record = null, bool forward = false) => new()
    {
        Upstream = Loopback.ClientOptions(upstream),
        Downstream = new NatNetServerOptions { Address = IPAddress.Loopback, CommandPort = 0, DataPort = 0, Mode = NatNetStreamingMode.Unicast },
        Processor = processor,
        RecordPath = record,
        AllowForwarding = forward,
    };

    [Fact]
    public async Task Relay_RepairsFramesInPassing_RelaysModelsAndVersion_AndMeasuresLatency()
    {
        using var upstream = Loopback.Server(version: NatNetVersion.V3_1, handler: (c, _) => c == "StartRecording" ? ResponseMessage.FromInt32(42) : null);
        upstream.SetModelDefinitions(TestFrames.Definitions());
        upstream.FrameRateHz = 200;
        using var pump = new FramePump(upstream);
        var processor = new LiftProcessor();
        using var relay = new NatNetRelay(RelayTo(upstream, processor, forward: true));
        relay.Start();
        using var downstream = Loopback.Client(relay.Downstream);
        var frames = 0;
        var wrong = 0;
        downstream.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) =>
        {
            var m = f.LabeledMarkers[0];
            if (m.Params != (LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel | LabeledMarkerParams.ModelSolved)
                || Math.Abs(m.Position.Y - 2f) > 1e-6 || Math.Abs(m.Position.X - f.FrameNumber / 1000f) > 1e-6)
            {
                Interlocked.Increment(ref wrong);
            }
            Interlocked.Increment(ref frames);
        };
        Wait.For(() => relay.Downstream.Version == NatNetVersion.V3_1, Patience, "the relay speaks the upstream's version");
        downstream.Start();
        Wait.For(() => Volatile.Read(ref frames) > 50 && downstream.ModelDefinitions is not null, Patience, "repaired frames downstream");
        Assert.Equal(0, Volatile.Read(ref wrong));
        Assert.Equal(NatNetVersion.V3_1, downstream.Version);
        Assert.Equal("Derrick", ((MarkerSetDescription)downstream.ModelDefinitions!.Descriptions[0]).Name);
        Assert.Equal(1, processor.SawDefinitions);
        Assert.True(relay.Statistics.FramesIn >= relay.Statistics.FramesOut && relay.Statistics.FramesOut > 50);
        Assert.Equal(0, relay.Statistics.FramesDropped);
        var latency = relay.Latency.Summarize();
        Assert.True(latency.Count > 50);
        Assert.InRange(latency.P50Microseconds, 0.1, 20_000);
        Wait.For(() => relay.Downstream.FrameRateHz == 200, Patience, "frame rate taken from the upstream");
        Assert.Contains("frames in", relay.FormatStatus(), StringComparison.Ordinal);

        var forwarded = await downstream.SendRequestAsync("StartRecording", TimeSpan.FromSeconds(2));
        Assert.Equal(NatNetRequestStatus.Answered, forwarded.Status);
        Assert.Equal(42, forwarded.Response!.Value);
        Assert.Equal(1, relay.Downstream.Statistics.ForwardedRequests);
    }

    [Fact]
    public async Task Relay_WithoutForwarding_AnswersMotiveChangingRequestsUnrecognized()
    {
        using var upstream = Loopback.Server(handler: (c, _) => c == "StartRecording" ? ResponseMessage.FromInt32(42) : null);
        using var relay = new NatNetRelay(RelayTo(upstream, null));
        relay.Start();
        using var downstream = Loopback.Client(relay.Downstream);
        downstream.Start();
        Wait.For(() => downstream.State == NatNetConnectionState.Connected, Patience, "connected downstream");
        var r = await downstream.SendRequestAsync("StartRecording", TimeSpan.FromSeconds(1));
        Assert.Equal(NatNetRequestStatus.Unrecognized, r.Status);
        Assert.Equal(0, relay.Downstream.Statistics.ForwardedRequests);
    }

    [Fact]
    public void Relay_MulticastingToTheGroupItListensTo_IsRefusedAsAConfigurationError()
    {
        var options = new NatNetRelayOptions
        {
            Upstream = new NatNetClientOptions { ConnectionType = NatNetConnectionType.Multicast },
            Downstream = new NatNetServerOptions { Mode = NatNetStreamingMode.Both },
        };
        var e = Assert.Throws<MarkerRepair.NatNet.Transport.NatNetBindException>(() => new NatNetRelay(options));
        Assert.Contains("239.255.42.99:1511", e.Message, StringComparison.Ordinal);
        using var fine = new NatNetRelay(options with { Downstream = options.Downstream with { MulticastGroup = IPAddress.Parse("239.255.42.100") } });
        Assert.True(fine.Downstream.Options.ReuseDataPort);
        using var unicastOnly = new NatNetRelay(options with { Downstream = new NatNetServerOptions { Mode = NatNetStreamingMode.Unicast } });
        Assert.True(unicastOnly.Downstream.Options.ReuseDataPort, "upstream multicast on the downstream data port");
    }

    [Fact]
    public void Relay_ProcessorThatThrows_DropsThoseFramesOnly()
    {
        using var upstream = Loopback.Server();
        using var pump = new FramePump(upstream);
        using var relay = new NatNetRelay(RelayTo(upstream, new ThrowingProcessor()));
        relay.Start();
        Wait.For(() => relay.Statistics.FramesIn > 40, Patience, "frames through the relay");
        Assert.True(relay.Statistics.ProcessorErrors > 10);
        Assert.True(relay.Statistics.FramesOut > 10);
        Assert.Equal(relay.Statistics.ProcessorErrors, relay.Statistics.FramesDropped);
        Assert.Equal(NatNetConnectionState.Connected, relay.Upstream.State);
    }

    [Fact]
    public async Task Record_ThenReplay_ReproducesTheUpstreamFramesBitForBit()
    {
        var path = Path.Combine(Path.GetTempPath(), "mr-relay-" + Guid.NewGuid().ToString("N") + ".mrraw");
        try
        {
            using (var upstream = Loopback.Server())
            {
                upstream.SetModelDefinitions(TestFrames.Definitions());
                using var pump = new FramePump(upstream);
                using var relay = new NatNetRelay(RelayTo(upstream, null, record: path));
                relay.Start();
                Wait.For(() => relay.Statistics.FramesIn > 60 && relay.Upstream.Statistics.ModelDefinitions > 0, Patience, "recorded frames");
            }
            var recorded = new List<byte[]>();
            var kinds = new HashSet<NatNetMessageId>();
            using (var reader = new RawRecordingReader(path))
            {
                long lastTicks = -1;
                while (reader.TryReadNext(out var r))
                {
                    Assert.True(r.Ticks >= lastTicks, "receive times are in order");
                    lastTicks = r.Ticks;
                    var id = NatNetPacket.Identify(r.Packet.Span)!.Value;
                    kinds.Add(id);
                    if (id == NatNetMessageId.FrameOfData)
                    {
                        recorded.Add(r.Packet.ToArray());
                    }
                }
                Assert.False(reader.TruncatedTail);
            }
            Assert.Contains(NatNetMessageId.ServerInfo, kinds);
            Assert.Contains(NatNetMessageId.ModelDef, kinds);
            Assert.True(recorded.Count > 60);

            using var replay = Loopback.Server();
            using var listener = Loopback.RawSocket();
            Loopback.Send(listener, Loopback.VendorConnect(), replay.CommandEndPoint);
            Loopback.Receive(listener, NatNetMessageId.ServerInfo, Patience);
            var player = new RawRecordingPlayer(path);
            var playing = player.PlayAsync(replay, speed: 4);
            var received = new List<byte[]>();
            while (received.Count < recorded.Count)
            {
                received.Add(Loopback.Receive(listener, NatNetMessageId.FrameOfData, Patience).Packet);
            }
            await playing.WaitAsync(Patience);
            Assert.Equal(recorded.Count, player.FramesSent);
            for (var i = 0; i < recorded.Count; i++)
            {
                Assert.Equal(recorded[i], received[i]);
            }
            Loopback.Send(listener, EmptyMessage.RequestModelDef, replay.CommandEndPoint);
            var (model, _) = Loopback.Receive(listener, NatNetMessageId.ModelDef, Patience);
            NatNetPacket.TryRead(model, out var p);
            Assert.True(ModelDefinitionsMessage.TryRead(p.Payload, NatNetVersion.V4_1, out var defs, out _).IsSuccess);
            Assert.Equal("Derrick", ((MarkerSetDescription)defs.Descriptions[0]).Name);
        }
        finally
        {
            File.Delete(path);
        }
    }
}
