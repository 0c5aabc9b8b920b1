using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Encode then decode equals the original, and re-encoding reproduces the bytes, for every message at every version.</summary>
public sealed class RoundTripTests
{
    public static TheoryData<string> Versions => SampleFrames.VersionTheory();

    private static byte[] Encode(INatNetMessage message, NatNetVersion version)
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var r = message.TryWrite(buffer, version);
        Assert.True(r.IsSuccess, $"{message.MessageId} at {version}: {r}");
        Assert.Equal(message.MessageId, NatNetPacket.Identify(buffer));
        return buffer.AsSpan(0, r.BytesWritten).ToArray();
    }

    /// <summary>Decodes a packet, checks every byte was used, and checks re-encoding gives the same bytes.</summary>
    private static INatNetMessage DecodeExactly(byte[] packet, NatNetVersion version, FrameOfData? frame = null)
    {
        var r = NatNetPacket.TryRead(packet, out var p);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(packet.Length - NatNetLimits.HeaderBytes, p.Payload.Length);
        r = NatNetDispatcher.TryDecode(packet, version, frame ?? new FrameOfData(), out var message, out var unread);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(0, unread);
        Assert.Equal(packet, Encode(message!, version));
        return message!;
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void FrameOfData_RichFrame_RoundTrips(string version)
    {
        var v = NatNetVersion.Parse(version);
        var original = SampleFrames.Rich(v);
        var packet = Encode(original, v);

        var decoded = (FrameOfData)DecodeExactly(packet, v);

        FrameAssert.Equal(original, decoded);
        Assert.Equal(v.IsAtLeast(2, 1) ? 1 : 0, decoded.Skeletons.Count);
        Assert.Equal(v.IsAtLeast(4, 1) ? 2 : 0, decoded.Assets.Count);
        Assert.Equal(v.IsAtLeast(2, 3) ? 12 : 0, decoded.LabeledMarkers.Count);
        Assert.Equal(v.IsAtLeast(2, 9) ? 2 : 0, decoded.ForcePlates.Entries.Count);
        Assert.Equal(v.IsAtLeast(2, 11) ? 1 : 0, decoded.Devices.Entries.Count);
        Assert.Equal(v.Major < 3 ? 3 * 3 + 5 * 2 : 0, decoded.RigidBodyMarkers.Count);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void FrameOfData_DecodeIntoUsedFrame_ReplacesEverything(string version)
    {
        var v = NatNetVersion.Parse(version);
        var big = Encode(SampleFrames.Rich(v, markers: 40, rigidBodies: 6, bones: 9), v);
        var small = SampleFrames.Rich(v, markers: 2, rigidBodies: 1, bones: 1);
        var reused = new FrameOfData();

        DecodeExactly(big, v, reused);
        var capacity = reused.LabeledMarkers.Capacity;
        var decoded = (FrameOfData)DecodeExactly(Encode(small, v), v, reused);

        Assert.Same(reused, decoded);
        FrameAssert.Equal(small, reused);
        Assert.Equal(capacity, reused.LabeledMarkers.Capacity);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void FrameOfData_SectionsTheVersionCannotCarry_AreLeftOut(string version)
    {
        var v = NatNetVersion.Parse(version);
        var richest = SampleFrames.Rich(NatNetVersion.V2_5);
        SampleFrames.Fill(richest, NatNetVersion.V4_2, 12, 3, 5);
        // also give it 2.x rigid-body markers, which 3.0+ streams drop
        richest.RigidBodyMarkers.Add(new RigidBodyMarker(new(1, 2, 3), 1, 0.01f));
        richest.RigidBodies[0] = richest.RigidBodies[0] with { FirstLegacyMarker = 0, LegacyMarkerCount = 1 };

        var decoded = (FrameOfData)DecodeExactly(Encode(richest, v), v);

        Assert.Equal(v.IsAtLeast(2, 1) ? 1 : 0, decoded.Skeletons.Count);
        Assert.Equal(v.IsAtLeast(4, 1) ? 2 : 0, decoded.Assets.Count);
        Assert.Equal(v.IsAtLeast(2, 3) ? 12 : 0, decoded.LabeledMarkers.Count);
        Assert.Equal(v.Major < 3 ? 1 : 0, decoded.RigidBodies[0].LegacyMarkerCount);
        Assert.Equal(richest.RigidBodies.Count, decoded.RigidBodies.Count);
        Assert.Equal(richest.FrameNumber, decoded.FrameNumber);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void ModelDefinitions_Rich_RoundTrip(string version)
    {
        var v = NatNetVersion.Parse(version);
        var original = SampleModelDefs.Rich(v);

        var decoded = (ModelDefinitionsMessage)DecodeExactly(Encode(original, v), v);

        ModelDefAssert.Equal(original, decoded);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void ModelDefinitions_TypesTheVersionCannotCarry_AreLeftOut(string version)
    {
        var v = NatNetVersion.Parse(version);
        var all = SampleModelDefs.Rich(NatNetVersion.V4_2);

        var decoded = (ModelDefinitionsMessage)DecodeExactly(Encode(all, v), v);

        var expected = all.Descriptions.Count(d => ModelDefinitionsMessage.IsSupported(d.Type, v));
        Assert.Equal(expected, decoded.Descriptions.Count);
        Assert.Equal(v.IsAtLeast(4, 1) ? 11 : v.IsAtLeast(3, 0) ? 9 : v.IsAtLeast(2, 9) ? 7 : 6, expected);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void Connect_RoundTrips(string version)
    {
        var v = NatNetVersion.Parse(version);
        var original = new ConnectMessage(
            new NatNetSender("MarkerRepair", new NatNetVersion(0, 1, 2, 3), v),
            v.IsAtLeast(4, 0) ? new NatNetConnectOptions(true, NatNetVersion.V3_1) : null);

        var packet = Encode(original, v);
        var decoded = (ConnectMessage)DecodeExactly(packet, v);

        Assert.Equal(original, decoded);
        Assert.Equal(v.IsAtLeast(4, 0) ? 4 + 270 : 4 + 264, packet.Length);
    }

    [Fact]
    public void Connect_LegacyPing_ReadsAsName()
    {
        byte[] packet = [0, 0, 5, 0, (byte)'P', (byte)'i', (byte)'n', (byte)'g', 0];
        var r = NatNetDispatcher.TryDecode(packet, default, new FrameOfData(), out var m, out var unread);
        Assert.True(r.IsSuccess);
        Assert.Equal(0, unread);
        Assert.Equal("Ping", Assert.IsType<ConnectMessage>(m).Sender.AppName);
    }

    [Fact]
    public void Connect_VendorPython41Layout_ReadsBitstreamRequest()
    {
        // NatNetClient.py 4.x: "Ping", zeros to 264, subscribed flag 0, version 4.1.0.0, padding, then a trailing NUL.
        var payload = new byte[271];
        "Ping"u8.CopyTo(payload);
        payload[265] = 4;
        payload[266] = 1;
        var r = ConnectMessage.TryRead(payload, default, out var c, out var consumed);
        Assert.True(r.IsSuccess);
        Assert.Equal(payload.Length, consumed);
        Assert.Equal("Ping", c.Sender.AppName);
        Assert.Equal(new NatNetConnectOptions(false, NatNetVersion.V4_1), c.Options);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void ServerInfo_RoundTrips(string version)
    {
        var v = NatNetVersion.Parse(version);
        var original = new ServerInfoMessage(
            new NatNetSender("Motive", new NatNetVersion(3, 1, 2, 0), v),
            v.IsAtLeast(3, 0) ? new NatNetConnectionInfo(10_000_000, 1511, true, IPAddress.Parse("239.255.42.99")) : null);

        var decoded = (ServerInfoMessage)DecodeExactly(Encode(original, v), v);

        Assert.Equal(original, decoded);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void Discovery_RoundTrips(string version)
    {
        var v = NatNetVersion.Parse(version);
        var original = new DiscoveryMessage(new NatNetSender("NatNetLib", v, v));
        Assert.Equal(original, DecodeExactly(Encode(original, v), v));
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void RequestAndMessageString_RoundTrip(string version)
    {
        var v = NatNetVersion.Parse(version);
        var request = new RequestMessage("SetPlaybackTakeName,Take 2024-01-01 Ünïcode");
        var text = new MessageStringMessage("Recording started");

        Assert.Equal(request.Command, ((RequestMessage)DecodeExactly(Encode(request, v), v)).Command);
        Assert.Equal(text, DecodeExactly(Encode(text, v), v));
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void Response_TextIntAndFloat_RoundTrip(string version)
    {
        var v = NatNetVersion.Parse(version);

        var text = (ResponseMessage)DecodeExactly(Encode(ResponseMessage.FromText("Live"), v), v);
        var integer = (ResponseMessage)DecodeExactly(Encode(ResponseMessage.FromInt32(-42), v), v);
        var single = (ResponseMessage)DecodeExactly(Encode(ResponseMessage.FromSingle(240f), v), v);
        var shortText = (ResponseMessage)DecodeExactly(Encode(ResponseMessage.FromText("Off"), v), v);

        Assert.Equal((NatNetResponseKind.Text, "Live"), (text.Kind, text.Text));
        Assert.Equal((NatNetResponseKind.Value, -42), (integer.Kind, integer.Value));
        Assert.Equal((NatNetResponseKind.Value, 240f), (single.Kind, single.ValueAsSingle));
        Assert.Equal((NatNetResponseKind.Text, "Off"), (shortText.Kind, shortText.Text));
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void Echo_RoundTrips(string version)
    {
        var v = NatNetVersion.Parse(version);
        var request = new EchoRequestMessage(long.MaxValue - 5);
        var response = new EchoResponseMessage(-1, 1_416_498_545_924);

        Assert.Equal(request, DecodeExactly(Encode(request, v), v));
        Assert.Equal(response, DecodeExactly(Encode(response, v), v));
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void EmptyMessages_RoundTrip(string version)
    {
        var v = NatNetVersion.Parse(version);
        EmptyMessage[] all =
        [
            EmptyMessage.RequestModelDef, EmptyMessage.RequestFrameOfData, EmptyMessage.Disconnect,
            EmptyMessage.KeepAlive, EmptyMessage.DisconnectByTimeout, EmptyMessage.UnrecognizedRequest,
        ];
        foreach (var m in all)
        {
            var packet = Encode(m, v);
            Assert.Equal(4, packet.Length);
            Assert.Equal(m, DecodeExactly(packet, v));
        }
    }

    [Fact]
    public void KeepAlive_WithTrailingNul_IsAccepted()
    {
        // The vendor's Python client sends a NUL after a zero-size payload.
        byte[] packet = [10, 0, 0, 0, 0];
        var r = NatNetPacket.TryRead(packet, out var p);
        Assert.True(r.IsSuccess);
        Assert.Equal(1, p.TrailingBytes);
        Assert.True(NatNetDispatcher.TryDecode(packet, default, new FrameOfData(), out var m, out _).IsSuccess);
        Assert.Equal(EmptyMessage.KeepAlive, m);
    }

    [Fact]
    public void RequestWithBinaryTail_IsForwardedUnchanged()
    {
        byte[] payload = [.. "service20,-1,"u8, 0x0D, 0x08, 0x0D, 0xCB, 0xAD, 0xFB, 0x15, 0xF5, 0];
        Assert.True(RequestMessage.TryRead(payload, default, out var request, out var consumed).IsSuccess);
        Assert.Equal(payload.Length, consumed);
        var packet = Encode(request, NatNetVersion.V3_0);
        Assert.Equal(payload, packet.AsSpan(4).ToArray());
    }
}
