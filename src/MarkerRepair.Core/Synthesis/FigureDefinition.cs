using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// The synthetic adult figure: 13 rigid segments (the hand is rigid with the forearm), 41 markers with
/// Motive Baseline-like labels, 3 or 4 per segment. Segment frames at rest are aligned with the body:
/// X forward, Y up, Z to the subject's right (right-handed, Y-up as NatNet). Lengths in metres, for a
/// subject of about 1.75 m (hip joints about 0.93 m above the floor standing).
/// </summary>
internal static class FigureDefinition
{
    public const int Pelvis = 0;
    public const int Thorax = 1;
    public const int Head = 2;
    public const int LUpperArm = 3;
    public const int LForearm = 4;
    public const int RUpperArm = 5;
    public const int RForearm = 6;
    public const int LThigh = 7;
    public const int LShank = 8;
    public const int LFoot = 9;
    public const int RThigh = 10;
    public const int RShank = 11;
    public const int RFoot = 12;
    public const int SegmentCount = 13;

    /// <summary>Height of the pelvis origin (mid hip joints) before the figure is set on the floor, metres
    /// (about its standing height; <see cref="FigureMotion"/> then lifts the body onto its feet).</summary>
    public const double PelvisHeightMetres = 0.93;

    public static IReadOnlyList<SegmentDefinition> Segments { get; } = BuildSegments();

    public static IReadOnlyList<MarkerDefinition> Markers { get; } = BuildMarkers();

    /// <summary>+1 for a right-side segment, -1 for a left-side one, 0 on the midline.</summary>
    public static int Side(int segment) => segment switch
    {
        LUpperArm or LForearm or LThigh or LShank or LFoot => -1,
        RUpperArm or RForearm or RThigh or RShank or RFoot => 1,
        _ => 0,
    };

    private static SegmentDefinition[] BuildSegments() =>
    [
        new("Pelvis", -1, Vec3.Zero),
        new("Thorax", Pelvis, new Vec3(-0.03, 0.10, 0)),
        new("Head", Thorax, new Vec3(0.0, 0.42, 0)),
        new("LUpperArm", Thorax, new Vec3(0.0, 0.36, -0.18)),
        new("LForearm", LUpperArm, new Vec3(0.0, -0.30, 0)),
        new("RUpperArm", Thorax, new Vec3(0.0, 0.36, 0.18)),
        new("RForearm", RUpperArm, new Vec3(0.0, -0.30, 0)),
        new("LThigh", Pelvis, new Vec3(0.0, 0.0, -0.085)),
        new("LShank", LThigh, new Vec3(0.0, -0.43, 0)),
        new("LFoot", LShank, new Vec3(0.0, -0.42, 0)),
        new("RThigh", Pelvis, new Vec3(0.0, 0.0, 0.085)),
        new("RShank", RThigh, new Vec3(0.0, -0.43, 0)),
        new("RFoot", RShank, new Vec3(0.0, -0.42, 0)),
    ];

    private static MarkerDefinition[] BuildMarkers()
    {
        var list = new List<MarkerDefinition>
        {
            new("WaistLFront", Pelvis, new Vec3(0.09, 0.05, -0.12)),
            new("WaistRFront", Pelvis, new Vec3(0.09, 0.05, 0.12)),
            new("WaistLBack", Pelvis, new Vec3(-0.10, 0.07, -0.06)),
            new("WaistRBack", Pelvis, new Vec3(-0.10, 0.07, 0.06)),
            new("BackTop", Thorax, new Vec3(-0.09, 0.38, 0.0)),
            new("BackLeft", Thorax, new Vec3(-0.12, 0.22, -0.09)),
            new("BackRight", Thorax, new Vec3(-0.12, 0.14, 0.10)),
            new("Chest", Thorax, new Vec3(0.11, 0.24, 0.0)),
            new("HeadTop", Head, new Vec3(0.0, 0.25, 0.0)),
            new("HeadFront", Head, new Vec3(0.10, 0.17, 0.0)),
            new("HeadSide", Head, new Vec3(0.0, 0.16, 0.085)),
        };
        AddArm(list, "L", LUpperArm, LForearm, -1);
        AddArm(list, "R", RUpperArm, RForearm, 1);
        AddLeg(list, "L", LThigh, LShank, LFoot, -1);
        AddLeg(list, "R", RThigh, RShank, RFoot, 1);
        return [.. list];
    }

    private static void AddArm(List<MarkerDefinition> list, string p, int upper, int fore, double s)
    {
        list.Add(new(p + "ShoulderTop", upper, new Vec3(0.0, 0.04, s * 0.02)));
        list.Add(new(p + "UArmHigh", upper, new Vec3(-0.03, -0.13, s * 0.055)));
        list.Add(new(p + "ElbowOut", upper, new Vec3(0.0, -0.27, s * 0.045)));
        list.Add(new(p + "WristOut", fore, new Vec3(0.0, -0.25, s * 0.03)));
        list.Add(new(p + "WristIn", fore, new Vec3(0.0, -0.25, -s * 0.03)));
        list.Add(new(p + "HandOut", fore, new Vec3(0.015, -0.33, s * 0.035)));
    }

    private static void AddLeg(List<MarkerDefinition> list, string p, int thigh, int shank, int foot, double s)
    {
        list.Add(new(p + "Thigh", thigh, new Vec3(0.0, -0.20, s * 0.08)));
        list.Add(new(p + "ThighFront", thigh, new Vec3(0.07, -0.28, s * 0.02)));
        list.Add(new(p + "KneeOut", thigh, new Vec3(0.0, -0.40, s * 0.06)));
        list.Add(new(p + "Shin", shank, new Vec3(0.0, -0.15, s * 0.06)));
        list.Add(new(p + "ShinFront", shank, new Vec3(0.05, -0.22, 0.0)));
        list.Add(new(p + "AnkleOut", shank, new Vec3(0.0, -0.40, s * 0.04)));
        list.Add(new(p + "Heel", foot, new Vec3(-0.07, -0.04, 0.0)));
        list.Add(new(p + "ToeOut", foot, new Vec3(0.14, -0.06, s * 0.045)));
        list.Add(new(p + "ToeIn", foot, new Vec3(0.15, -0.06, -s * 0.02)));
    }
}
