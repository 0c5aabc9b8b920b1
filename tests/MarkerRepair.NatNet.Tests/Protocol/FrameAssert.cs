using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Field-by-field comparison of two frames.</summary>
internal static class FrameAssert
{
    private static void Same<T>(NatNetArray<T> expected, NatNetArray<T> actual, string name)
        where T : struct
    {
        Assert.True(expected.Count == actual.Count, $"{name}: count {actual.Count}, expected {expected.Count}");
        var e = expected.AsSpan();
        var a = actual.AsSpan();
        for (var i = 0; i < e.Length; i++)
        {
            Assert.True(e[i].Equals(a[i]), $"{name}[{i}]: {a[i]}, expected {e[i]}");
        }
    }

    public static void Equal(FrameOfData expected, FrameOfData actual)
    {
        Assert.Equal(expected.FrameNumber, actual.FrameNumber);
        Same(expected.MarkerSets, actual.MarkerSets, nameof(FrameOfData.MarkerSets));
        Same(expected.MarkerSetMarkers, actual.MarkerSetMarkers, nameof(FrameOfData.MarkerSetMarkers));
        Same(expected.OtherMarkers, actual.OtherMarkers, nameof(FrameOfData.OtherMarkers));
        Same(expected.RigidBodies, actual.RigidBodies, nameof(FrameOfData.RigidBodies));
        Same(expected.RigidBodyMarkers, actual.RigidBodyMarkers, nameof(FrameOfData.RigidBodyMarkers));
        Same(expected.Skeletons, actual.Skeletons, nameof(FrameOfData.Skeletons));
        Same(expected.SkeletonBones, actual.SkeletonBones, nameof(FrameOfData.SkeletonBones));
        Same(expected.Assets, actual.Assets, nameof(FrameOfData.Assets));
        Same(expected.AssetRigidBodies, actual.AssetRigidBodies, nameof(FrameOfData.AssetRigidBodies));
        Same(expected.AssetMarkers, actual.AssetMarkers, nameof(FrameOfData.AssetMarkers));
        Same(expected.LabeledMarkers, actual.LabeledMarkers, nameof(FrameOfData.LabeledMarkers));
        Same(expected.ForcePlates.Entries, actual.ForcePlates.Entries, "ForcePlates.Entries");
        Same(expected.ForcePlates.Channels, actual.ForcePlates.Channels, "ForcePlates.Channels");
        Same(expected.ForcePlates.Samples, actual.ForcePlates.Samples, "ForcePlates.Samples");
        Same(expected.Devices.Entries, actual.Devices.Entries, "Devices.Entries");
        Same(expected.Devices.Channels, actual.Devices.Channels, "Devices.Channels");
        Same(expected.Devices.Samples, actual.Devices.Samples, "Devices.Samples");
        Assert.Equal(expected.Latency, actual.Latency);
        Assert.Equal(expected.Timecode, actual.Timecode);
        Assert.Equal(expected.TimecodeSubframe, actual.TimecodeSubframe);
        Assert.Equal(expected.Timestamp, actual.Timestamp);
        Assert.Equal(expected.CameraMidExposureTimestamp, actual.CameraMidExposureTimestamp);
        Assert.Equal(expected.CameraDataReceivedTimestamp, actual.CameraDataReceivedTimestamp);
        Assert.Equal(expected.TransmitTimestamp, actual.TransmitTimestamp);
        Assert.Equal(expected.PrecisionTimestampSeconds, actual.PrecisionTimestampSeconds);
        Assert.Equal(expected.PrecisionTimestampFractionalSeconds, actual.PrecisionTimestampFractionalSeconds);
        Assert.Equal(expected.Params, actual.Params);
        Assert.Equal(expected.EndOfDataTag, actual.EndOfDataTag);
    }
}
