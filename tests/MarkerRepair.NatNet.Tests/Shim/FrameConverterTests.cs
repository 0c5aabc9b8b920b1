using MarkerRepair.NatNet.Protocol;
using MarkerRepair.Tests;
using NatNetML;

namespace MarkerRepair.NatNet.Tests.Shim;

public sealed class FrameConverterTests
{
    private static FrameOfData Decode(string file)
    {
        var bytes = File.ReadAllBytes(SharedData.File(file));
        Assert.True(NatNetPacket.TryRead(bytes, out var packet).IsSuccess);
        var frame = new FrameOfData();
        var result = FrameOfData.TryRead(packet.Payload, NatNetVersion.V3_0, frame, out _);
        Assert.True(result.IsSuccess, result.ToString());
        return frame;
    }

    /// <summary>Expected values from raw/SampleClient_output.txt (the vendor SampleClient's print of frame 162734).</summary>
    [Fact]
    public void Fill_RealMotiveFrame_MatchesWhatTheVendorSampleClientPrinted()
    {
        var source = Decode("natnet/python_natnet/test_data/mocapframe_packet_v3.bin");
        var data = new FrameOfMocapData();
        FrameConverter.Fill(source, data);
        Assert.Equal(162734, data.iFrame);
        Assert.Equal(1356.12, data.fTimestamp, 2);
        Assert.Equal(0, data.nMarkerSets);
        Assert.Equal(5, data.nOtherMarkers);
        Assert.Equal((0.13f, 1.51f, -0.89f), Round(data.OtherMarkers[0].x, data.OtherMarkers[0].y, data.OtherMarkers[0].z));
        Assert.Equal(1, data.nRigidBodies);
        var rb = data.RigidBodies[0];
        Assert.Equal(2, rb.ID);
        Assert.True(rb.Tracked);
        Assert.Equal((0.17f, 1.45f, -0.73f), Round(rb.x, rb.y, rb.z));
        Assert.Equal((-0.05f, 0.51f, 0.04f), Round(rb.qx, rb.qy, rb.qz));
        Assert.Equal(-0.86f, MathF.Round(rb.qw, 2));
        Assert.Equal(0, data.nSkeletons);
        Assert.Equal(6, data.nMarkers);
        for (var i = 0; i < 5; i++)
        {
            Assert.Equal(2 << 16 | (i + 1), data.LabeledMarkers[i].ID);
            Assert.Equal(0x0A, data.LabeledMarkers[i].parameters);
            Assert.Equal(0.02f, MathF.Round(data.LabeledMarkers[i].size, 2));
        }
        Assert.Equal(50007, data.LabeledMarkers[5].ID);
        Assert.Equal(0x12, data.LabeledMarkers[5].parameters);
        Assert.Equal((0.17f, 1.51f, -0.84f), Round(data.LabeledMarkers[5].x, data.LabeledMarkers[5].y, data.LabeledMarkers[5].z));
        Assert.Equal(0, data.nForcePlates);
        Assert.False(data.bRecording);
        Assert.True(data.CameraMidExposureTimestamp > 0);
    }

    [Fact]
    public void Fill_ReusesItsObjects_AndAllocatesNothingOnceWarm()
    {
        var a = Decode("natnet/python_natnet/test_data/mocapframe_packet_v3.bin");
        var b = Decode("natnet/python_natnet/test_data/mocapframe_packet_occluded_v3.bin");
        var data = new FrameOfMocapData();
        FrameConverter.Fill(a, data);
        FrameConverter.Fill(b, data);
        Assert.Equal(269007, data.iFrame);
        Assert.Equal(2, data.nMarkerSets);
        Assert.Equal("FakeTree", data.MarkerSets[0].MarkerSetName);
        Assert.Equal(4, data.nMarkers);
        Assert.Equal(0x0B, data.LabeledMarkers[0].parameters);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 100; i++)
            {
                FrameConverter.Fill(i % 2 == 0 ? a : b, data);
            }
        });
        Assert.Equal(0, allocated);
        var copy = FrameConverter.Copy(data);
        Assert.NotSame(data.LabeledMarkers[0], copy.LabeledMarkers[0]);
        Assert.Equal(data.LabeledMarkers[0].ID, copy.LabeledMarkers[0].ID);
        Assert.Equal(data.nMarkers, copy.LabeledMarkers.Length);
    }

    private static (float, float, float) Round(float x, float y, float z) => (MathF.Round(x, 2), MathF.Round(y, 2), MathF.Round(z, 2));
}
