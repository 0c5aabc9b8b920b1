using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Repair;

/// <summary>
/// In-memory NatNet frames with known motion for the repair processor: marker set "Derrick" (model id 1,
/// markers A, B, C, D, ids 1&lt;&lt;16|1..4) plus Motive's "all" set (full labels), every marker moving at
/// constant velocity (0.5 m/s along X, 0.2 m/s along Z) from its own start, frame rate 120 Hz, metres, Y-up.
/// </summary>
internal static class RepairFrames
{
    public const double RateHz = 120;
    public const int MarkerCount = 4;
    public static readonly string[] Names = ["A", "B", "C", "D"];
    public static readonly Vector3 Velocity = new(0.5f, 0f, 0.2f);

    public static int IdOf(int marker) => LabeledMarker.MakeId(1, marker + 1);

    public static ModelDefinitionsMessage Definitions(string setName = "Derrick") => new(
    [
        new MarkerSetDescription(setName, Names),
        new MarkerSetDescription("all", [.. Names.Select(n => setName + ":" + n)]),
    ]);

    /// <summary>The true position of <paramref name="marker"/> at <paramref name="frameNumber"/>.</summary>
    public static Vector3 Truth(int marker, int frameNumber)
    {
        var t = (float)(frameNumber / RateHz);
        var start = new Vector3(0.1f * marker, 1.0f + 0.05f * marker, -0.2f * marker);
        return start + Velocity * t;
    }

    /// <summary>Fills <paramref name="frame"/> (cleared) with every marker but those in <paramref name="hidden"/>.</summary>
    public static FrameOfData Fill(FrameOfData frame, int frameNumber, params int[] hidden)
    {
        frame.Clear();
        frame.FrameNumber = frameNumber;
        frame.Timestamp = frameNumber / RateHz;
        Span<Vector3> set = stackalloc Vector3[MarkerCount];
        for (var m = 0; m < MarkerCount; m++)
        {
            set[m] = hidden.Contains(m) ? Vector3.Zero : Truth(m, frameNumber);
        }
        frame.AddMarkerSet("Derrick", set);
        frame.AddMarkerSet("all", set);
        for (var m = 0; m < MarkerCount; m++)
        {
            if (!hidden.Contains(m))
            {
                frame.LabeledMarkers.Add(Measured(m, frameNumber));
            }
        }
        return frame;
    }

    public static LabeledMarker Measured(int marker, int frameNumber) =>
        new(IdOf(marker), Truth(marker, frameNumber), 0.014f, LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, 0.0003f + 0.0001f * marker);

    public static LabeledMarker Unlabeled(int id, Vector3 position) =>
        new(id, position, 0.012f, LabeledMarkerParams.Unlabeled | LabeledMarkerParams.PointCloudSolved, 0.0005f);

    /// <summary>The labeled marker with <paramref name="id"/>, or null.</summary>
    public static LabeledMarker? Find(FrameOfData frame, int id)
    {
        foreach (var m in frame.LabeledMarkers.AsSpan())
        {
            if (m.Id == id)
            {
                return m;
            }
        }
        return null;
    }
}
