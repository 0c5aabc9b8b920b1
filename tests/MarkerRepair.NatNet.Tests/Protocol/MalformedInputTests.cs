using System.Buffers;
using System.Buffers.Binary;
using System.Numerics;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Hostile and broken input is rejected with a reason and a location, never thrown; oversize output is reported.</summary>
public sealed class MalformedInputTests
{
    private static byte[] FramePayload(NatNetVersion v, FrameOfData? f = null)
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var r = (f ?? SampleFrames.Rich(v)).TryWrite(buffer, v);
        Assert.True(r.IsSuccess);
        return buffer.AsSpan(4, r.BytesWritten - 4).ToArray();
    }

    [Fact]
    public void Frame_LyingMarkerSetCount_IsInvalidCountAtItsOffset()
    {
        var payload = FramePayload(NatNetVersion.V3_0);
        BinaryPrimitives.WriteInt32LittleEndian(payload.AsSpan(4), int.MaxValue);
        var frame = new FrameOfData();

        var r = FrameOfData.TryRead(payload, NatNetVersion.V3_0, frame, out var consumed);

        Assert.Equal(NatNetReadStatus.InvalidCount, r.Status);
        Assert.Equal("FrameOfData.MarkerSets.Count", r.Field);
        Assert.Equal(4, r.Offset);
        Assert.Equal(0, consumed);
        Assert.True(frame.MarkerSetMarkers.Capacity < 1024);
    }

    [Fact]
    public void Frame_NegativeLabeledMarkerCount_IsInvalidCount()
    {
        var f = new FrameOfData { FrameNumber = 1 };
        f.LabeledMarkers.Add(new LabeledMarker(1, Vector3.One, 0.01f, LabeledMarkerParams.None, 0));
        var payload = FramePayload(NatNetVersion.V3_0, f);
        // frame number, 0 sets, 0 others, 0 rigid bodies, 0 skeletons, then the labeled-marker count at 20
        Assert.Equal(1, BinaryPrimitives.ReadInt32LittleEndian(payload.AsSpan(20)));
        BinaryPrimitives.WriteInt32LittleEndian(payload.AsSpan(20), -3);

        var r = FrameOfData.TryRead(payload, NatNetVersion.V3_0, new FrameOfData(), out _);

        Assert.Equal(NatNetReadStatus.InvalidCount, r.Status);
        Assert.Equal("FrameOfData.LabeledMarkers.Count", r.Field);
        Assert.Equal(20, r.Offset);
    }

    [Theory]
    [MemberData(nameof(Versions))]
    public void Frame_EveryTruncation_IsRejectedNotThrown(string version)
    {
        var v = NatNetVersion.Parse(version);
        var payload = FramePayload(v);
        var frame = new FrameOfData();
        for (var length = 0; length < payload.Length; length++)
        {
            var r = FrameOfData.TryRead(payload.AsSpan(0, length), v, frame, out var consumed);
            Assert.False(r.IsSuccess, $"length {length} accepted");
            Assert.True(r.Status is NatNetReadStatus.Truncated or NatNetReadStatus.InvalidCount or NatNetReadStatus.SectionSizeMismatch, r.ToString());
            Assert.InRange(r.Offset, 0, length);
            Assert.Equal(0, consumed);
        }
    }

    public static TheoryData<string> Versions => SampleFrames.VersionTheory();

    [Fact]
    public void Frame41_WrongSectionByteCount_IsSectionSizeMismatch()
    {
        var f = new FrameOfData { FrameNumber = 9 };
        f.AddMarkerSet("a", [Vector3.One]);
        var payload = FramePayload(NatNetVersion.V4_1, f);
        // frame number, marker-set count, then the marker-set section's byte count
        Assert.Equal(2 + 4 + 12, BinaryPrimitives.ReadInt32LittleEndian(payload.AsSpan(8)));
        BinaryPrimitives.WriteInt32LittleEndian(payload.AsSpan(8), 2 + 4 + 12 - 1);

        var r = FrameOfData.TryRead(payload, NatNetVersion.V4_1, new FrameOfData(), out _);

        Assert.Equal(NatNetReadStatus.SectionSizeMismatch, r.Status);
        Assert.Equal("FrameOfData.MarkerSets.ByteCount", r.Field);
    }

    [Fact]
    public void Frame41_ByteCountPastTheEnd_IsInvalidCount()
    {
        var payload = FramePayload(NatNetVersion.V4_1);
        BinaryPrimitives.WriteInt32LittleEndian(payload.AsSpan(8), 1 << 30);
        var r = FrameOfData.TryRead(payload, NatNetVersion.V4_1, new FrameOfData(), out _);
        Assert.Equal(NatNetReadStatus.InvalidCount, r.Status);
        Assert.Equal(8, r.Offset);
    }

    [Fact]
    public void Frame_UnterminatedMarkerSetName_IsTruncated()
    {
        byte[] payload = [1, 0, 0, 0, 1, 0, 0, 0, .. "abcdefgh"u8];
        var r = FrameOfData.TryRead(payload, NatNetVersion.V3_0, new FrameOfData(), out _);
        Assert.Equal(NatNetReadStatus.Truncated, r.Status);
        Assert.Equal("FrameOfData.MarkerSets.Name", r.Field);
    }

    [Theory]
    [InlineData(1, 9)]
    [InlineData(5, 0)]
    [InlineData(255, 255)]
    public void Frame_UnsupportedVersion_IsRejected(byte major, byte minor)
    {
        var r = FrameOfData.TryRead(new byte[64], new NatNetVersion(major, minor), new FrameOfData(), out _);
        Assert.Equal(NatNetReadStatus.UnsupportedVersion, r.Status);
        var w = new FrameOfData().TryWrite(new byte[64], new NatNetVersion(major, minor));
        Assert.Equal(NatNetWriteStatus.UnsupportedVersion, w.Status);
    }

    [Fact]
    public void Frame_TooLargeForOneDatagram_IsReportedNotTruncated()
    {
        var f = new FrameOfData { FrameNumber = 1 };
        for (var i = 0; i < 3000; i++)
        {
            f.LabeledMarkers.Add(new LabeledMarker(i, Vector3.One, 0.01f, LabeledMarkerParams.PointCloudSolved, 0));
        }
        var buffer = new byte[NatNetLimits.MaxPacketBytes];

        var r = f.TryWrite(buffer, NatNetVersion.V4_1);

        Assert.Equal(NatNetWriteStatus.PayloadTooLarge, r.Status);
        Assert.Equal(0, r.BytesWritten);
        // even with a bigger buffer the limit holds
        Assert.Equal(NatNetWriteStatus.PayloadTooLarge, f.TryWrite(new byte[200_000], NatNetVersion.V4_1).Status);
        // 3,000 markers * 26 bytes = 78,000 > 65,503; 2,000 * 26 = 52,000 fits
        f.LabeledMarkers.Clear();
        for (var i = 0; i < 2000; i++)
        {
            f.LabeledMarkers.Add(new LabeledMarker(i, Vector3.One, 0.01f, LabeledMarkerParams.PointCloudSolved, 0));
        }
        Assert.True(f.TryWrite(buffer, NatNetVersion.V4_1).IsSuccess);
    }

    [Fact]
    public void Write_IntoSmallBuffer_IsDestinationTooSmall()
    {
        var f = SampleFrames.Rich(NatNetVersion.V4_1);
        var r = f.TryWrite(new byte[100], NatNetVersion.V4_1);
        Assert.Equal(NatNetWriteStatus.DestinationTooSmall, r.Status);
        Assert.NotNull(r.Field);
        Assert.Equal(NatNetWriteStatus.DestinationTooSmall, EmptyMessage.KeepAlive.TryWrite(new byte[3], default).Status);
    }

    [Fact]
    public void Write_ToBufferWriter_AdvancesByThePacket()
    {
        var writer = new ArrayBufferWriter<byte>();
        var r = new EchoRequestMessage(7).TryWrite(writer, NatNetVersion.V3_0);
        Assert.True(r.IsSuccess);
        Assert.Equal(12, writer.WrittenCount);
        Assert.Equal(12, r.BytesWritten);
    }

    [Fact]
    public void Write_InvalidStrings_AreInvalidValue()
    {
        var longName = new string('x', 300);
        Assert.Equal(NatNetWriteStatus.InvalidValue, new ServerInfoMessage(new NatNetSender(longName, default, default)).TryWrite(new byte[1000], NatNetVersion.V3_0).Status);
        Assert.Equal(NatNetWriteStatus.InvalidValue, new RequestMessage("a\0b").TryWrite(new byte[1000], NatNetVersion.V3_0).Status);
        var f = new FrameOfData();
        f.AddMarkerSet("bad\0name", []);
        Assert.Equal(NatNetWriteStatus.InvalidValue, f.TryWrite(new byte[1000], NatNetVersion.V3_0).Status);
    }

    [Fact]
    public void Write_InconsistentRanges_AreInvalidValue()
    {
        var f = new FrameOfData();
        f.Skeletons.Add(new SkeletonData(1, 0, 5));
        var r = f.TryWrite(new byte[1000], NatNetVersion.V3_0);
        Assert.Equal(NatNetWriteStatus.InvalidValue, r.Status);
        Assert.Equal("FrameOfData.Skeletons.Range", r.Field);
    }

    [Fact]
    public void Packet_DeclaredPayloadLongerThanDatagram_IsPayloadSizeMismatch()
    {
        byte[] packet = [7, 0, 200, 0, 1, 2, 3];
        Assert.Equal(NatNetReadStatus.PayloadSizeMismatch, NatNetPacket.TryRead(packet, out _).Status);
        Assert.Equal(NatNetReadStatus.Truncated, NatNetPacket.TryRead([7, 0, 0], out _).Status);
        Assert.Equal(NatNetReadStatus.PayloadSizeMismatch, NatNetDispatcher.TryDecode(packet, NatNetVersion.V3_0, new FrameOfData(), out var m, out _).Status);
        Assert.Null(m);
    }

    [Fact]
    public void Packet_UnknownMessageId_IsWrongMessageId()
    {
        byte[] packet = [55, 0, 0, 0];
        var r = NatNetDispatcher.TryDecode(packet, NatNetVersion.V3_0, new FrameOfData(), out var m, out _);
        Assert.Equal(NatNetReadStatus.WrongMessageId, r.Status);
        Assert.Null(m);
        Assert.False(NatNetPacket.IsKnown((NatNetMessageId)55));
    }

    [Fact]
    public void ModelDef_LyingCounts_AreInvalidCountWithoutAllocating()
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var r = SampleModelDefs.Rich(NatNetVersion.V3_0).TryWrite(buffer, NatNetVersion.V3_0);
        var payload = buffer.AsSpan(4, r.BytesWritten - 4).ToArray();
        BinaryPrimitives.WriteInt32LittleEndian(payload, 1_000_000_000);

        var result = default(NatNetReadResult);
        var allocated = AllocationProbe.Least(() => result = ModelDefinitionsMessage.TryRead(payload, NatNetVersion.V3_0, out _, out _), warmUps: 30);

        Assert.Equal(NatNetReadStatus.InvalidCount, result.Status);
        Assert.Equal("ModelDef.Count", result.Field);
        Assert.True(allocated < 10_000, $"{allocated} bytes allocated for a rejected count");
    }

    [Fact]
    public void ModelDef_UnknownTypeBefore41_IsInvalidValue()
    {
        byte[] payload = [1, 0, 0, 0, 9, 0, 0, 0, 0];
        var r = ModelDefinitionsMessage.TryRead(payload, NatNetVersion.V3_0, out _, out _);
        Assert.Equal(NatNetReadStatus.InvalidValue, r.Status);
        Assert.Equal("ModelDef.Type", r.Field);
        Assert.Equal(4, r.Offset);
    }

    [Fact]
    public void ReadResult_ToString_NamesStatusOffsetAndField()
    {
        var r = NatNetReadResult.Fail(NatNetReadStatus.Truncated, "FrameOfData.Timestamp", 120);
        Assert.Equal("Truncated at byte 120 (FrameOfData.Timestamp)", r.ToString());
        Assert.Equal("Ok", NatNetReadResult.Success.ToString());
    }
}
