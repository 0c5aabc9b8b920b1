using System.Net;
using System.Numerics;
using MarkerRepair.NatNet.Capture;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Tests.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Capture;

public sealed class TrafficCaptureTests
{
    // SampleClient prints with %3.2f: a printed value is within half a unit of the last place (plus float slack).
    private const float Printed = 0.0051f;

    private static readonly Lazy<IReadOnlyList<CapturedUdpDatagram>> Datagrams =
        new(() => UdpCapture.ReadUdpDatagrams(SharedData.File(NatNetCaptures.Traffic)));

    private static readonly Lazy<SampleClientLog> Log =
        new(() => SampleClientLog.Parse(SharedData.File(NatNetCaptures.SampleClientOutput)));

    [Fact]
    public void ReadUdpDatagrams_Traffic_FindsTheWholeSession()
    {
        var counts = new Dictionary<NatNetMessageId, int>();
        foreach (var d in Datagrams.Value)
        {
            var id = NatNetPacket.Identify(d.Payload.Span);
            Assert.NotNull(id);
            counts[id.Value] = counts.GetValueOrDefault(id.Value) + 1;
        }

        Assert.Equal(550, Datagrams.Value.Count);
        Assert.Equal(1, counts[NatNetMessageId.Discovery]);
        Assert.Equal(2, counts[NatNetMessageId.ServerInfo]);
        Assert.Equal(1, counts[NatNetMessageId.Connect]);
        Assert.Equal(4, counts[NatNetMessageId.Request]);
        Assert.Equal(3, counts[NatNetMessageId.Response]);
        Assert.Equal(9, counts[NatNetMessageId.EchoRequest]);
        Assert.Equal(9, counts[NatNetMessageId.EchoResponse]);
        Assert.Equal(1, counts[NatNetMessageId.RequestModelDef]);
        Assert.Equal(1, counts[NatNetMessageId.ModelDef]);
        Assert.Equal(1, counts[NatNetMessageId.UnrecognizedRequest]);
        Assert.Equal(518, counts[NatNetMessageId.FrameOfData]);
    }

    [Fact]
    public void ReadUdpDatagrams_Traffic_HasEndpointsAndOrderedTimestamps()
    {
        var list = Datagrams.Value;
        var discovery = list[0];
        Assert.Equal(NatNetMessageId.Discovery, NatNetPacket.Identify(discovery.Payload.Span));
        Assert.Equal(IPAddress.Parse("192.168.0.100"), discovery.Source.Address);
        Assert.Equal(new IPEndPoint(IPAddress.Parse("192.168.0.255"), 1510), discovery.Destination);
        Assert.Equal(new DateTimeOffset(2017, 10, 29, 2, 27, 2, TimeSpan.Zero), discovery.Timestamp.AddTicks(-(discovery.Timestamp.Ticks % TimeSpan.TicksPerSecond)));
        for (var i = 1; i < list.Count; i++)
        {
            Assert.True(list[i].Timestamp >= list[i - 1].Timestamp, $"datagram {i} goes back in time");
        }
        foreach (var d in list)
        {
            if (NatNetPacket.Identify(d.Payload.Span) == NatNetMessageId.FrameOfData)
            {
                Assert.Equal(new IPEndPoint(IPAddress.Parse("192.168.0.106"), 1511), d.Source);
                Assert.Equal(new IPEndPoint(IPAddress.Parse("239.255.42.99"), 1511), d.Destination);
                Assert.Equal(336, d.Payload.Length);
            }
        }
    }

    [Fact]
    public void Decode_EveryNatNetPacketInTraffic_ConsumesEveryByte()
    {
        var frame = new FrameOfData();
        var messages = new List<INatNetMessage>();
        foreach (var d in Datagrams.Value)
        {
            var r = NatNetDispatcher.TryDecode(d.Payload.Span, NatNetVersion.V3_0, frame, out var message, out var unread);
            Assert.True(r.IsSuccess, $"{d.BlockOffset}: {r}");
            Assert.Equal(0, unread);
            messages.Add(message is FrameOfData ? frame : message!);
        }

        var connect = Assert.Single(messages.OfType<ConnectMessage>());
        Assert.Equal("NatNetLib", connect.Sender.AppName);
        Assert.All(messages.OfType<ServerInfoMessage>(), s =>
        {
            Assert.Equal("Motive", s.Sender.AppName);
            Assert.Equal(3312787, s.ConnectionInfo!.Value.HighResClockFrequency);
        });
        var requests = messages.OfType<RequestMessage>().Select(r => r.Command).ToList();
        Assert.Contains("FrameRate", requests);
        Assert.Contains("AnalogSamplesPerMocapFrame", requests);
        Assert.Contains("TestRequest", requests);
        Assert.Contains(requests, r => r.StartsWith("service20,", StringComparison.Ordinal));
        var responses = messages.OfType<ResponseMessage>().ToList();
        Assert.Equal(120f, responses.Single(r => r.Kind == NatNetResponseKind.Value && r.Value != 0).ValueAsSingle);
        Assert.Single(responses, r => r.Kind == NatNetResponseKind.Value && r.Value == 0);
        Assert.Single(responses, r => r.Kind == NatNetResponseKind.Binary);
        var echoRequests = messages.OfType<EchoRequestMessage>().ToList();
        var echoResponses = messages.OfType<EchoResponseMessage>().ToList();
        Assert.Equal(echoRequests.Select(e => e.ClientTimestamp), echoResponses.Select(e => e.RequestTimestamp));
        var modelDef = Assert.Single(messages.OfType<ModelDefinitionsMessage>());
        Assert.Equal("RaceQuad", Assert.IsType<RigidBodyDescription>(modelDef.Descriptions[0]).Name);
    }

    [Fact]
    public void Encode_OfEveryDecodedTrafficPacket_ReproducesTheBytes()
    {
        var frame = new FrameOfData();
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var exact = 0;
        foreach (var d in Datagrams.Value)
        {
            Assert.True(NatNetDispatcher.TryDecode(d.Payload.Span, NatNetVersion.V3_0, frame, out var message, out _).IsSuccess);
            var w = message!.TryWrite(buffer, NatNetVersion.V3_0);
            Assert.True(w.IsSuccess, w.ToString());
            var id = message.MessageId;
            if (id is NatNetMessageId.ServerInfo or NatNetMessageId.UnrecognizedRequest)
            {
                // Not canonical on the wire: Motive leaves stale bytes after the name's NUL and sends a
                // 264-byte stale buffer with UNRECOGNIZED_REQUEST. The meaningful parts are checked elsewhere.
                continue;
            }
            Assert.True(d.Payload.Span.SequenceEqual(buffer.AsSpan(0, w.BytesWritten)), $"{id} at block {d.BlockOffset} re-encodes differently");
            exact++;
        }
        Assert.Equal(550 - 3, exact);
    }

    [Fact]
    public void Frames_MatchEverythingSampleClientPrinted()
    {
        var log = Log.Value;
        Assert.Equal("Motive (ver. 2.1.0.0)", log.Application);
        Assert.Equal("3.0.0.0", log.NatNetVersion);
        Assert.Equal(251, log.Frames.Count);

        var serverInfo = DecodeAll().OfType<ServerInfoMessage>().First();
        Assert.Equal("Motive", serverInfo.Sender.AppName);
        Assert.Equal("2.1.0.0", serverInfo.Sender.AppVersion.ToString());
        Assert.Equal(log.NatNetVersion, serverInfo.Sender.NatNetVersion.ToString());
        double frequency = serverInfo.ConnectionInfo!.Value.HighResClockFrequency;
        var responses = DecodeAll().OfType<ResponseMessage>().Where(r => r.Kind == NatNetResponseKind.Value).ToList();
        Assert.Equal(log.FrameRate, responses[0].ValueAsSingle);
        Assert.Equal(log.AnalogSamplesPerMocapFrame, responses[1].Value);

        var frames = new Dictionary<int, FrameOfData>();
        foreach (var d in Datagrams.Value)
        {
            if (NatNetPacket.Identify(d.Payload.Span) != NatNetMessageId.FrameOfData)
            {
                continue;
            }
            var f = new FrameOfData();
            NatNetPacket.TryRead(d.Payload.Span, out var p);
            Assert.True(FrameOfData.TryRead(p.Payload, NatNetVersion.V3_0, f, out _).IsSuccess);
            Assert.True(frames.TryAdd(f.FrameNumber, f), $"frame {f.FrameNumber} captured twice");
        }

        var compared = 0;
        foreach (var expected in log.Frames)
        {
            Assert.True(frames.TryGetValue(expected.FrameId, out var f), $"frame {expected.FrameId} printed but not captured");
            Assert.Equal(expected.Timestamp, f.Timestamp, 0.0051);
            Assert.Equal("00:00:00:00.0", expected.Timecode);
            Assert.Equal(0u, f.Timecode);
            Assert.Equal(0u, f.TimecodeSubframe);
            // SampleClient 3.0: software latency = transmit - camera data received; system latency = transmit - mid-exposure.
            Assert.Equal(expected.SoftwareLatencyMs, (f.TransmitTimestamp - f.CameraDataReceivedTimestamp) * 1000.0 / frequency, 0.0051);
            Assert.Equal(expected.SystemLatencyMs, (f.TransmitTimestamp - f.CameraMidExposureTimestamp) * 1000.0 / frequency, 0.0051);

            Assert.Equal(expected.OtherMarkerCount, f.OtherMarkers.Count);
            Assert.Equal(expected.OtherMarkers.Count, f.OtherMarkers.Count);
            for (var i = 0; i < expected.OtherMarkers.Count; i++)
            {
                NearPrinted(expected.OtherMarkers[i], f.OtherMarkers[i]);
            }

            Assert.Equal(expected.RigidBodyCount, f.RigidBodies.Count);
            for (var i = 0; i < expected.RigidBodies.Count; i++)
            {
                var (id, error, valid, pose) = expected.RigidBodies[i];
                var rb = f.RigidBodies[i];
                Assert.Equal(id, rb.Id);
                Assert.Equal(error, rb.MeanError, Printed);
                Assert.Equal(valid, rb.TrackingValid);
                Assert.Equal(7, pose.Length);
                NearPrinted(new Vector3(pose[0], pose[1], pose[2]), rb.Position);
                Assert.Equal(pose[3], rb.Orientation.X, Printed);
                Assert.Equal(pose[4], rb.Orientation.Y, Printed);
                Assert.Equal(pose[5], rb.Orientation.Z, Printed);
                Assert.Equal(pose[6], rb.Orientation.W, Printed);
            }

            Assert.Equal(expected.LabeledMarkerCount, f.LabeledMarkers.Count);
            Assert.Equal(expected.LabeledMarkers.Count, f.LabeledMarkers.Count);
            for (var i = 0; i < expected.LabeledMarkers.Count; i++)
            {
                var e = expected.LabeledMarkers[i];
                var m = f.LabeledMarkers[i];
                Assert.Equal(e.Model, m.ModelId);
                Assert.Equal(e.Marker, m.MarkerId);
                Assert.Equal(e.Occluded, (m.Params & LabeledMarkerParams.Occluded) != 0);
                Assert.Equal(e.PcSolved, (m.Params & LabeledMarkerParams.PointCloudSolved) != 0);
                Assert.Equal(e.ModelSolved, (m.Params & LabeledMarkerParams.ModelSolved) != 0);
                Assert.Equal(e.Size, m.Size, Printed);
                NearPrinted(e.Position, m.Position);
            }
            compared++;
        }
        Assert.Equal(251, compared);
    }

    private static void NearPrinted(Vector3 printed, Vector3 actual)
    {
        Assert.True(Math.Abs(printed.X - actual.X) <= Printed && Math.Abs(printed.Y - actual.Y) <= Printed && Math.Abs(printed.Z - actual.Z) <= Printed,
            $"{actual} does not print as {printed}");
    }

    private static List<INatNetMessage> DecodeAll()
    {
        var list = new List<INatNetMessage>();
        foreach (var d in Datagrams.Value)
        {
            if (NatNetPacket.Identify(d.Payload.Span) == NatNetMessageId.FrameOfData)
            {
                continue;
            }
            Assert.True(NatNetDispatcher.TryDecode(d.Payload.Span, NatNetVersion.V3_0, new FrameOfData(), out var m, out _).IsSuccess);
            list.Add(m!);
        }
        return list;
    }
}
