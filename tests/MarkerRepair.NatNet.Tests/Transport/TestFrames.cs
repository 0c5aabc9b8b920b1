using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>Known frames and model definitions for loopback tests.</summary>
internal static class TestFrames
{
    public static ModelDefinitionsMessage Definitions(string setName = "Derrick", int markers = 3) =>
        new([
            new MarkerSetDescription(setName, Enumerable.Range(1, markers).Select(i => "M" + i).ToArray()),
            new RigidBodyDescription("Bat", 7, -1, Vector3.Zero, [new RigidBodyMarkerDescription(new Vector3(0.1f, 0, 0), 0, "Bat_1")]),
        ]);

    /// <summary>Fills <paramref name="frame"/> with frame <paramref name="number"/>: <paramref name="markers"/> labeled markers of model 1
    /// at (number/1000 + i, 1, 2), one rigid body id 7.</summary>
    public static FrameOfData Fill(FrameOfData frame, int number, int markers = 3)
    {
        frame.Clear();
        frame.FrameNumber = number;
        frame.Timestamp = number / 100.0;
        Span<Vector3> set = stackalloc Vector3[markers];
        for (var i = 0; i < markers; i++)
        {
            set[i] = new Vector3(number / 1000f + i, 1, 2);
            frame.LabeledMarkers.Add(new LabeledMarker(LabeledMarker.MakeId(1, i + 1), set[i], 0.014f,
                LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, 0.0005f));
        }
        frame.AddMarkerSet("Derrick", set);
        frame.AddRigidBody(new RigidBodyData(7, new Vector3(1, 2, 3), Quaternion.Identity, 0.001f, RigidBodyParams.TrackingValid));
        return frame;
    }
}
