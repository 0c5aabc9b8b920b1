using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Synthetic frames with every section a version can carry populated (values exactly representable in float32).</summary>
internal static class SampleFrames
{
    public static readonly NatNetVersion[] Versions =
    [
        NatNetVersion.V2_5, NatNetVersion.V2_7, NatNetVersion.V2_9, NatNetVersion.V3_0,
        NatNetVersion.V3_1, NatNetVersion.V4_0, NatNetVersion.V4_1, NatNetVersion.V4_2,
    ];

    public static TheoryData<string> VersionTheory()
    {
        var data = new TheoryData<string>();
        foreach (var v in Versions)
        {
            data.Add(v.ToString());
        }
        return data;
    }

    private static float F(int i, int k) => ((i * 37) + (k * 11)) % 2000 / 1024f - 0.75f;

    private static Quaternion Q(int i) => Quaternion.Normalize(new Quaternion(F(i, 1), F(i, 2), F(i, 3), 1f));

    /// <summary>A frame with everything <paramref name="version"/> carries.</summary>
    public static FrameOfData Rich(NatNetVersion version, int markers = 12, int rigidBodies = 3, int bones = 5)
    {
        var f = new FrameOfData();
        Fill(f, version, markers, rigidBodies, bones);
        return f;
    }

    public static void Fill(FrameOfData f, NatNetVersion version, int markers, int rigidBodies, int bones)
    {
        f.Clear();
        var legacy = version.Major < 3;
        var withParams = version.IsAtLeast(2, 6);
        f.FrameNumber = 123456;
        var positions = new Vector3[markers];
        for (var i = 0; i < markers; i++)
        {
            positions[i] = new Vector3(F(i, 1), F(i, 2) + 1, F(i, 3));
        }
        f.AddMarkerSet("Derrick", positions);
        f.AddMarkerSet("all", positions);
        f.OtherMarkers.Add(new Vector3(0.5f, 1.25f, -0.125f));
        f.OtherMarkers.Add(new Vector3(-0.5f, 1.5f, 0.25f));
        for (var r = 0; r < rigidBodies; r++)
        {
            var rb = new RigidBodyData(r + 1, new Vector3(F(r, 4), F(r, 5), F(r, 6)), Q(r), 0.0005f * (r + 1),
                withParams ? RigidBodyParams.TrackingValid : RigidBodyParams.None);
            RigidBodyMarker[] inside = legacy
                ? [new(new Vector3(F(r, 7), 1, 0), 100 + r, 0.014f), new(new Vector3(0, F(r, 8), 1), 200 + r, 0.0125f), new(new Vector3(1, 0, F(r, 9)), 300 + r, 0.015f)]
                : [];
            f.AddRigidBody(rb, inside);
        }
        if (version.IsAtLeast(2, 1))
        {
            var boneData = new RigidBodyData[bones];
            for (var b = 0; b < bones; b++)
            {
                var id = version.Major >= 3 ? LabeledMarker.MakeId(7, b + 1) : b + 1;
                var first = f.RigidBodyMarkers.Count;
                var count = 0;
                if (legacy)
                {
                    f.RigidBodyMarkers.Add(new RigidBodyMarker(new Vector3(F(b, 10), F(b, 11), 0.5f), 400 + b, 0.016f));
                    f.RigidBodyMarkers.Add(new RigidBodyMarker(new Vector3(F(b, 12), 0.25f, F(b, 13)), 500 + b, 0.016f));
                    count = 2;
                }
                boneData[b] = new RigidBodyData(id, new Vector3(F(b, 14), F(b, 15), F(b, 16)), Q(b + 10), 0.001f,
                    withParams ? (b % 2 == 0 ? RigidBodyParams.TrackingValid : RigidBodyParams.None) : RigidBodyParams.None, first, count);
            }
            f.AddSkeleton(7, boneData);
        }
        if (version.IsAtLeast(4, 1))
        {
            for (var a = 0; a < 2; a++)
            {
                RigidBodyData[] rbs =
                [
                    new(LabeledMarker.MakeId(20 + a, 1), new Vector3(1, 2, 3), Q(a + 20), 0.002f, RigidBodyParams.TrackingValid),
                    new(LabeledMarker.MakeId(20 + a, 2), new Vector3(-1, 2, -3), Q(a + 21), 0.003f, RigidBodyParams.None),
                ];
                LabeledMarker[] ms =
                [
                    new(LabeledMarker.MakeId(20 + a, 1), new Vector3(0.25f, 1, 0), 0.015f, LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, 0.0001f),
                    new(LabeledMarker.MakeId(20 + a, 2), new Vector3(0.5f, 1, 0), 0.015f, LabeledMarkerParams.Occluded | LabeledMarkerParams.HasModel, 0f),
                    new(LabeledMarker.MakeId(20 + a, 3), new Vector3(0.75f, 1, 0), 0.015f, LabeledMarkerParams.ModelSolved | LabeledMarkerParams.Active, 0.0002f),
                ];
                f.AddAsset(20 + a, rbs, ms);
            }
        }
        if (version.IsAtLeast(2, 3))
        {
            LabeledMarkerParams[] bits =
            [
                LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel,
                LabeledMarkerParams.Occluded | LabeledMarkerParams.HasModel,
                LabeledMarkerParams.ModelSolved | LabeledMarkerParams.HasModel,
                LabeledMarkerParams.Unlabeled | LabeledMarkerParams.PointCloudSolved,
                LabeledMarkerParams.Active | LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel,
            ];
            for (var i = 0; i < markers; i++)
            {
                f.LabeledMarkers.Add(new LabeledMarker(
                    LabeledMarker.MakeId(i % 5 == 3 ? 0 : 1, i % 5 == 3 ? 50000 + i : i + 1),
                    positions[i],
                    0.0140625f,
                    withParams ? bits[i % bits.Length] : LabeledMarkerParams.None,
                    version.IsAtLeast(3, 0) ? 0.0001220703125f * i : 0f));
            }
        }
        if (version.IsAtLeast(2, 9))
        {
            f.ForcePlates.AddEntry(1);
            f.ForcePlates.AddChannel([1.5f, 2.5f, 3.5f]);
            f.ForcePlates.AddChannel([-1.5f]);
            f.ForcePlates.AddEntry(2);
            f.ForcePlates.AddChannel([]);
        }
        if (version.IsAtLeast(2, 11))
        {
            f.Devices.AddEntry(9);
            f.Devices.AddChannel([0.125f, 0.25f]);
            f.Devices.AddChannel([0.375f, 0.5f]);
        }
        f.Latency = version.Major < 3 ? 0.25f : 0f;
        f.Timecode = 0x01020304;
        f.TimecodeSubframe = 2;
        f.Timestamp = version.IsAtLeast(2, 7) ? 1234.567890123 : version.IsAtLeast(2, 6) ? 1234.5 : 0;
        if (version.IsAtLeast(3, 0))
        {
            f.CameraMidExposureTimestamp = 1_416_498_545_000;
            f.CameraDataReceivedTimestamp = 1_416_498_546_000;
            f.TransmitTimestamp = 1_416_498_547_000;
        }
        if (version.IsAtLeast(4, 1))
        {
            f.PrecisionTimestampSeconds = 1_700_000_000;
            f.PrecisionTimestampFractionalSeconds = 0x80000000;
        }
        f.Params = withParams ? FrameParams.Recording | FrameParams.TrackedModelsChanged : FrameParams.None;
    }

    /// <summary>The benchmark frame: NatNet 4.1, 50 labeled markers, 13 rigid bodies, a 21-bone skeleton.</summary>
    public static FrameOfData Benchmark41()
    {
        var f = new FrameOfData();
        Fill(f, NatNetVersion.V4_1, 50, 13, 21);
        f.Assets.Clear();
        f.AssetRigidBodies.Clear();
        f.AssetMarkers.Clear();
        f.ForcePlates.Clear();
        f.Devices.Clear();
        return f;
    }
}
