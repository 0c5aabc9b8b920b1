using System.Net;
using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

public sealed class CaptureDecodeTests
{
    private const float Tol = 1e-6f;

    public static TheoryData<string, string> Captures => NatNetCaptures.Theory();

    [Theory]
    [MemberData(nameof(Captures))]
    public void Decode_EveryCapture_ConsumesEveryPayloadByte(string file, string version)
    {
        var packet = NatNetCaptures.Read(file);
        var payload = NatNetCaptures.Payload(packet);
        var result = NatNetDispatcher.TryDecode(packet, NatNetVersion.Parse(version), new FrameOfData(), out var message, out var unread);

        Assert.True(result.IsSuccess, $"{file}: {result}");
        Assert.NotNull(message);
        Assert.Equal(0, unread);
        Assert.True(payload.Length > 0 || message is EmptyMessage);
    }

    [Theory]
    [MemberData(nameof(Captures))]
    public void Encode_OfDecodedCapture_ReproducesTheBytes(string file, string version)
    {
        var v = NatNetVersion.Parse(version);
        var packet = NatNetCaptures.Read(file);
        var result = NatNetDispatcher.TryDecode(packet, v, new FrameOfData(), out var message, out _);
        Assert.True(result.IsSuccess, result.ToString());

        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var written = message!.TryWrite(buffer, v);
        Assert.True(written.IsSuccess, written.ToString());
        var encoded = buffer.AsSpan(0, written.BytesWritten).ToArray();

        Assert.Equal(packet.Length, encoded.Length);
        if (file.EndsWith("serverinfo_packet_v3.bin", StringComparison.Ordinal))
        {
            // Motive does not zero the 256-byte name field after its NUL; we do. Everything else is identical.
            Assert.Equal(packet.AsSpan(0, 4 + 7).ToArray(), encoded.AsSpan(0, 4 + 7).ToArray());
            Assert.Equal(packet.AsSpan(4 + 256).ToArray(), encoded.AsSpan(4 + 256).ToArray());
            Assert.True(encoded.AsSpan(4 + 7, 256 - 7).IndexOfAnyExcept((byte)0) < 0);
        }
        else
        {
            Assert.Equal(packet, encoded);
        }
    }

    private static FrameOfData Frame(string file, NatNetVersion version)
    {
        var frame = new FrameOfData();
        var payload = NatNetCaptures.Payload(NatNetCaptures.Read(file));
        var r = FrameOfData.TryRead(payload, version, frame, out var consumed);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(payload.Length, consumed);
        return frame;
    }

    private static void Near(Vector3 expected, Vector3 actual, float tol = Tol) =>
        Assert.True(Vector3.Distance(expected, actual) <= tol, $"{actual} != {expected}");

    [Fact]
    public void Frame30_Mocapframe_HasKnownContent()
    {
        var f = Frame(NatNetCaptures.PythonNatNet + "mocapframe_packet_v3.bin", NatNetVersion.V3_0);

        Assert.Equal(162734, f.FrameNumber);
        Assert.Equal(0, f.MarkerSets.Count);
        Assert.Equal(5, f.OtherMarkers.Count);
        var rb = Assert.Single(f.RigidBodies.AsSpan().ToArray());
        Assert.Equal(2, rb.Id);
        Assert.True(rb.TrackingValid);
        Assert.Equal(0, rb.LegacyMarkerCount);
        Assert.Equal(0, f.Skeletons.Count);
        Assert.Equal(6, f.LabeledMarkers.Count);
        for (var i = 0; i < 5; i++)
        {
            var m = f.LabeledMarkers[i];
            Assert.Equal(2, m.ModelId);
            Assert.Equal(i + 1, m.MarkerId);
            Assert.Equal(LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, m.Params);
            // the legacy "other" markers are the same points as the labeled ones
            Near(f.OtherMarkers[i], m.Position);
        }
        var unlabeled = f.LabeledMarkers[5];
        Assert.Equal(0, unlabeled.ModelId);
        Assert.Equal(50007, unlabeled.MarkerId);
        Assert.Equal(LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.Unlabeled, unlabeled.Params);
        Assert.Equal(0, f.ForcePlates.Entries.Count);
        Assert.Equal(0, f.Devices.Entries.Count);
        Assert.Equal(1356.1167, f.Timestamp, 4);
        Assert.True(f.CameraMidExposureTimestamp < f.CameraDataReceivedTimestamp);
        Assert.True(f.CameraDataReceivedTimestamp < f.TransmitTimestamp);
        Assert.Equal(FrameParams.None, f.Params);
        Assert.Equal(0, f.EndOfDataTag);
    }

    [Fact]
    public void Frame30_Occluded_HasOccludedRigidBodyMarkerAndOneMissing()
    {
        var f = Frame(NatNetCaptures.PythonNatNet + "mocapframe_packet_occluded_v3.bin", NatNetVersion.V3_0);

        Assert.Equal(269007, f.FrameNumber);
        Assert.Equal(2, f.MarkerSets.Count);
        Assert.Equal("FakeTree", f.MarkerSets[0].Name);
        Assert.Equal(5, f.MarkerSets[0].MarkerCount);
        Assert.Equal("all", f.MarkerSets[1].Name);
        Assert.Equal(5, f.MarkerSets[1].MarkerCount);
        Near(new Vector3(-0.1684834212064743f, 0.2831866443157196f, 0.4908055067062378f), f.GetMarkerSetMarkers(0)[0]);
        var rb = f.RigidBodies[0];
        Assert.Equal(7, rb.Id);
        Near(new Vector3(-0.15413156151771545f, 0.28294479846954346f, 0.4706643223762512f), rb.Position);
        Assert.Equal(-0.9999861717224121f, rb.Orientation.W, 6);
        Assert.Equal(4, f.LabeledMarkers.Count);
        for (var i = 0; i < 4; i++)
        {
            Assert.Equal(7, f.LabeledMarkers[i].ModelId);
            Assert.Equal(i + 2, f.LabeledMarkers[i].MarkerId);
        }
        var occluded = f.LabeledMarkers[0];
        Assert.Equal(LabeledMarkerParams.Occluded | LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, occluded.Params);
        Assert.True(occluded.Occluded);
        Assert.False(f.LabeledMarkers[1].Occluded);
    }

    [Theory]
    [InlineData("frame-motive-1.5.0-001.bin", "2.5", 92881, "Rigid Body 1", -0.3015673756599426f, 0.08478303998708725f, 1.1143304109573364f, 2, 1)]
    [InlineData("frame-motive-1.5.0-002.bin", "2.5", 92882, "Rigid Body 1", float.NaN, 0f, 0f, 2, 1)]
    [InlineData("frame-motive-1.7.2-001.bin", "2.7", 411213, "Rigid Body 1", -0.053684335201978683f, 0.09942619502544403f, -1.398537039756775f, 2, 1)]
    [InlineData("frame-motive-1.7.2-002.bin", "2.7", 411214, "Rigid Body 1", float.NaN, 0f, 0f, 2, 1)]
    [InlineData("frame-motive-1.9.0-001.bin", "2.9", 11823217, "Triangle", 0.34420645236968994f, 0.015133044682443142f, 0.15054433047771454f, 0, 2)]
    [InlineData("frame-motive-1.9.0-002.bin", "2.9", 11823218, "Triangle", float.NaN, 0f, 0f, 0, 2)]
    public void Frame2x_NatNetDecode_HasKnownContent(string file, string version, int frameNumber, string setName, float x, float y, float z, int otherMarkers, int rigidBodyId)
    {
        var v = NatNetVersion.Parse(version);
        var f = Frame(NatNetCaptures.NatNetDecode + file, v);

        Assert.Equal(frameNumber, f.FrameNumber);
        Assert.Equal(2, f.MarkerSets.Count);
        Assert.Equal(setName, f.MarkerSets[0].Name);
        Assert.Equal("all", f.MarkerSets[1].Name);
        Assert.Equal(3, f.MarkerSets[0].MarkerCount);
        Assert.Equal(3, f.MarkerSets[1].MarkerCount);
        if (!float.IsNaN(x))
        {
            Near(new Vector3(x, y, z), f.GetMarkerSetMarkers(0)[0]);
        }
        // the "all" set holds the same points
        Assert.Equal(f.GetMarkerSetMarkers(0).ToArray(), f.GetMarkerSetMarkers(1).ToArray());
        Assert.Equal(otherMarkers, f.OtherMarkers.Count);
        var rb = Assert.Single(f.RigidBodies.AsSpan().ToArray());
        Assert.Equal(rigidBodyId, rb.Id);
        // 2.x rigid bodies carry their markers: 3 of them, the same points as the marker set
        Assert.Equal(3, rb.LegacyMarkerCount);
        var inside = f.GetLegacyMarkers(rb);
        Assert.Equal([1, 2, 3], inside.ToArray().Select(m => m.Id));
        Assert.Equal(0, f.Skeletons.Count);
        Assert.Equal(3, f.LabeledMarkers.Count);
        Assert.Equal(0, f.EndOfDataTag);
        Assert.True(f.Latency > 0);
        if (v.IsAtLeast(2, 7))
        {
            // the 2.x "latency" float and the 2.7 double timestamp agree
            Assert.Equal(f.Latency, f.Timestamp, 0.01);
            Assert.Equal(f.Timestamp, f.FrameNumber / 120.0, 1.0);
        }
        else
        {
            Assert.Equal(0, f.Timestamp);
            Assert.Equal(LabeledMarkerParams.None, f.LabeledMarkers[0].Params);
        }
        if (v.IsAtLeast(2, 9))
        {
            Assert.Equal(0, f.ForcePlates.Entries.Count);
        }
    }

    [Fact]
    public void Frame25_RigidBody_HasKnownPose()
    {
        var f = Frame(NatNetCaptures.NatNetDecode + "frame-motive-1.5.0-001.bin", NatNetVersion.V2_5);
        var rb = f.RigidBodies[0];
        Near(new Vector3(-0.2631579041481018f, 0.039126746356487274f, 1.1235183477401733f), rb.Position);
        Assert.Equal(0.9999975562095642f, rb.Orientation.W, 6);
        Assert.Equal(RigidBodyParams.None, rb.Params);
        Near(new Vector3(-0.24560749530792236f, 0.1687806248664856f, 1.2753326892852783f), f.OtherMarkers[0]);
    }

    [Fact]
    public void ModelDef30_HasRaceQuad()
    {
        var payload = NatNetCaptures.Payload(NatNetCaptures.Read(NatNetCaptures.PythonNatNet + "modeldef_packet_v3.bin"));
        var r = ModelDefinitionsMessage.TryRead(payload, NatNetVersion.V3_0, out var md, out var consumed);

        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(payload.Length, consumed);
        Assert.Equal(3, md.Descriptions.Count);
        var rb = Assert.IsType<RigidBodyDescription>(md.Descriptions[0]);
        Assert.Equal("RaceQuad", rb.Name);
        Assert.Equal(2, rb.Id);
        Assert.Equal(-1, rb.ParentId);
        Assert.Equal(Vector3.Zero, rb.Offset);
        Assert.Equal(5, rb.Markers.Count);
        Near(new Vector3(0.161159f, 0.0350516f, -0.0321813f), rb.Markers[0].Offset, 1e-6f);
        Assert.All(rb.Markers, m => Assert.Equal(0, m.ActiveLabel));
        var set = Assert.IsType<MarkerSetDescription>(md.Descriptions[1]);
        Assert.Equal("RaceQuad", set.Name);
        Assert.Equal(["Marker1", "Marker2", "Marker3", "Marker4", "Marker5"], set.MarkerNames);
        var all = Assert.IsType<MarkerSetDescription>(md.Descriptions[2]);
        Assert.Equal("all", all.Name);
        Assert.Equal(["RaceQuad_1", "RaceQuad_2", "RaceQuad_3", "RaceQuad_4", "RaceQuad_5"], all.MarkerNames);
    }

    [Fact]
    public void ServerInfo30_HasConnectionInfo()
    {
        var payload = NatNetCaptures.Payload(NatNetCaptures.Read(NatNetCaptures.PythonNatNet + "serverinfo_packet_v3.bin"));
        var r = ServerInfoMessage.TryRead(payload, default, out var info, out var consumed);

        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(279, consumed);
        Assert.Equal("Motive", info.Sender.AppName);
        Assert.Equal(new NatNetVersion(2, 1), info.Sender.AppVersion);
        Assert.Equal(NatNetVersion.V3_0, info.Sender.NatNetVersion);
        var c = Assert.NotNull(info.ConnectionInfo);
        Assert.Equal(3312787, c.HighResClockFrequency);
        Assert.Equal(1511, c.DataPort);
        Assert.True(c.IsMulticast);
        Assert.Equal(IPAddress.Parse("239.255.42.99"), c.MulticastGroup);
    }

    [Theory]
    [InlineData("frame-motive-1.5.0-000.bin", "2.5")]
    [InlineData("frame-motive-1.7.2-000.bin", "2.7")]
    [InlineData("frame-motive-1.9.0-000.bin", "2.9")]
    public void ServerInfo2x_HasNoConnectionInfo(string file, string version)
    {
        var payload = NatNetCaptures.Payload(NatNetCaptures.Read(NatNetCaptures.NatNetDecode + file));
        var r = ServerInfoMessage.TryRead(payload, default, out var info, out var consumed);

        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(264, consumed);
        Assert.Equal("NatNetLib", info.Sender.AppName);
        Assert.Equal(NatNetVersion.Parse(version), info.Sender.NatNetVersion);
        Assert.Null(info.ConnectionInfo);
    }

    [Theory]
    [InlineData("connect_packet_v3.bin")]
    [InlineData("discovery_packet_v3.bin")]
    public void ConnectAndDiscovery30_CarryNatNetLib30(string file)
    {
        var packet = NatNetCaptures.Read(NatNetCaptures.PythonNatNet + file);
        var r = NatNetDispatcher.TryDecode(packet, default, new FrameOfData(), out var message, out _);
        Assert.True(r.IsSuccess);
        var sender = message switch
        {
            ConnectMessage c => c.Sender,
            DiscoveryMessage d => d.Sender,
            _ => throw new InvalidOperationException(message?.ToString()),
        };
        Assert.Equal("NatNetLib", sender.AppName);
        Assert.Equal(NatNetVersion.V3_0, sender.AppVersion);
        Assert.Equal(NatNetVersion.V3_0, sender.NatNetVersion);
        if (message is ConnectMessage connect)
        {
            Assert.Null(connect.Options);
        }
    }

    [Fact]
    public void Echo30_RequestAndResponse_Match()
    {
        var req = NatNetCaptures.Payload(NatNetCaptures.Read(NatNetCaptures.PythonNatNet + "echorequest_packet_v3.bin"));
        var resp = NatNetCaptures.Payload(NatNetCaptures.Read(NatNetCaptures.PythonNatNet + "echoresponse_packet_v3.bin"));

        Assert.True(EchoRequestMessage.TryRead(req, default, out var request, out var c1).IsSuccess);
        Assert.True(EchoResponseMessage.TryRead(resp, default, out var response, out var c2).IsSuccess);
        Assert.Equal(8, c1);
        Assert.Equal(16, c2);
        Assert.Equal(278554190, request.ClientTimestamp);
        Assert.Equal(request.ClientTimestamp, response.RequestTimestamp);
        Assert.Equal(1416498545924, response.ServerTimestamp);
    }
}
