using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Every C3D in shared/data/takes/kineticstoolkit against the values its README.txt lists.</summary>
public sealed class C3dRealFileTests
{
    private static readonly string[] TennisLabels =
    [
        "Derrick:C7", "Derrick:CLAV", "Derrick:LANK", "Derrick:LASI", "Derrick:LBHD", "Derrick:LELB",
        "Derrick:LFHD", "Derrick:LFIN", "Derrick:LFRM", "Derrick:LHEE", "Derrick:LKNE", "Derrick:LPSI",
    ];

    private static readonly Dictionary<string, Expected> Files = new()
    {
        ["Eb015pr.c3d"] = new(50, 450, 26, 0, LengthUnit.Millimetres, -0.08333f, 16, UpAxis.Z,
            ["RFT1", "RFT2", "RFT3", "LFT1", "LFT2", "LFT3", "RSK1", "RSK2", "RSK3", "RSK4", "LSK1", "LSK2"],
            new GapStats(0.0193, 10, 12, 47, 1, 12, 12)),
        ["kinematics_basket_sprint.c3d"] = new(120, 3678, 26, 0, LengthUnit.Metres, -1f, 0, UpAxis.Unknown,
            ["WheelchairL:Marker1", "SWL:Marker2", "WheelchairL:Marker2", "ArmL:Marker1", "SWL:Marker3", "ArmL:Marker2",
             "ArmL:Marker3", "SWL:Marker4", "WheelchairL:Marker4", "ArmL:Marker4", "WheelchairL:Marker3", "SWL:Marker1"],
            new GapStats(0.3876, 26, 803, 1760, 780, 3, 1760)),
        ["kinematics_tennis_serve.c3d"] = new(50, 1092, 39, 0, LengthUnit.Metres, -1f, 0, UpAxis.Unknown,
            TennisLabels, new GapStats(0, 0, 0, 0, 0, 0, 0)),
        ["kinematics_tennis_serve_2players.c3d"] = new(50, 599, 78, 51, LengthUnit.Metres, -1f, 0, UpAxis.Unknown,
            TennisLabels, new GapStats(0, 0, 0, 0, 0, 0, 0)),
        ["kinematics_tennis_serve_nan.c3d"] = new(50, 1092, 39, 0, LengthUnit.Metres, -1f, 0, UpAxis.Unknown,
            TennisLabels, new GapStats(0.0034, 1, 10, 42, 10, 11, 42)),
        ["walkingOptiTrack.c3d"] = new(160, 3361, 12, 0, LengthUnit.Millimetres, 0.1449f, 0, UpAxis.Z,
            ["Foot_Marker1", "Foot_Marker2", "Foot_Marker3", "Foot_Marker4", "Foot_Marker5", "Knee_Marker1",
             "Knee_Marker2", "Knee_Marker3", "Knee_Marker4", "Leg_Marker1", "Leg_Marker2", "Leg_Marker3"],
            new GapStats(0.0743, 12, 123, 1007, 122, 7, 121)),
    };

    public static TheoryData<string> FileNames => [.. Files.Keys];

    internal static string PathOf(string file) => SharedData.File("takes/kineticstoolkit/" + file);

    [Theory]
    [MemberData(nameof(FileNames))]
    public void Read_RealFile_MatchesReadmeRateFramesLabelsAndUnits(string file)
    {
        var e = Files[file];
        var take = C3dFile.Read(PathOf(file));

        Assert.Equal("c3d", take.SourceFormat);
        Assert.Equal(e.Rate, take.FrameRateHz, 6);
        Assert.Equal(e.Frames, take.FrameCount);
        Assert.Equal(e.Markers, take.MarkerCount);
        Assert.Equal(e.FirstFrame, take.FirstFrame);
        Assert.Equal(e.Unit, take.SourceUnit);
        Assert.Equal(e.Up, take.UpAxis);
        Assert.Equal(e.FirstLabels, take.MarkerNames.Take(e.FirstLabels.Length));
        var doc = Assert.IsType<C3dDocument>(take.SourceDocument);
        Assert.Equal(e.Scale, doc.Scale, 4);
        Assert.Equal(e.AnalogChannels, doc.AnalogChannelCount);
        Assert.NotNull(take.Residuals);
    }

    [Theory]
    [MemberData(nameof(FileNames))]
    public void Read_RealFile_GapStatisticsMatchReadme(string file)
    {
        var e = Files[file].Gaps;
        var s = GapStats.Of(C3dFile.Read(PathOf(file)));

        Assert.Equal(e.MissingFraction, s.MissingFraction, 0.00005);
        Assert.Equal(e.MarkersWithGaps, s.MarkersWithGaps);
        Assert.Equal(e.Gaps, s.Gaps);
        Assert.Equal(e.Longest, s.Longest);
        Assert.Equal(e.InteriorGaps, s.InteriorGaps);
        Assert.Equal(e.InteriorMedian, s.InteriorMedian);
        Assert.Equal(e.InteriorLongest, s.InteriorLongest);
    }

    [Theory]
    [MemberData(nameof(FileNames))]
    public void Read_RealFile_PositionsAreMetresAndResidualsOnlyWherePresent(string file)
    {
        var take = C3dFile.Read(PathOf(file));
        var residuals = take.Residuals!;
        for (var i = 0; i < take.Positions.Length; i++)
        {
            var p = take.Positions[i];
            Assert.Equal(p.IsValid, !float.IsNaN(residuals[i]));
            if (p.IsValid)
            {
                // Every take here is a room-sized capture: a coordinate beyond 20 m means a unit error.
                Assert.InRange(Math.Abs(p.X) + Math.Abs(p.Y) + Math.Abs(p.Z), 1e-6, 20.0);
                Assert.True(residuals[i] >= 0);
            }
        }
    }

    [Fact]
    public void Read_TennisServe_FirstSampleInMetres()
    {
        var take = C3dFile.Read(PathOf("kinematics_tennis_serve.c3d"));
        var p = take.Get(0, 0);
        Assert.Equal(-0.37206408381462097, p.X, 12);
        Assert.Equal(2.1586902141571045, p.Y, 12);
        Assert.Equal(1.4260714054107666, p.Z, 12);
        Assert.Equal(0f, take.Residuals![0]);
    }

    [Fact]
    public void Read_Eb015pr_FloatMillimetresWithResidualAndCameraMask()
    {
        var take = C3dFile.Read(PathOf("Eb015pr.c3d"));
        var p = take.Get(0, 0);
        Assert.Equal(0.24858334350585938, p.X, 12);
        Assert.Equal(0.22683334350585938, p.Y, 12);
        Assert.Equal(0.03741666793823242, p.Z, 12);
        // Word 15888 = 0x3E10: residual 0x10 = 16 steps of 0.0833 mm, cameras 0x3E.
        Assert.Equal(16 * 0.0833333358168602 * 0.001, take.Residuals![0], 9);
        var doc = (C3dDocument)take.SourceDocument!;
        Assert.Equal(0x3E, doc.CameraMask(0, 0));
        Assert.Equal(C3dProcessorType.Intel, doc.Processor);
    }

    [Fact]
    public void Read_Eb015pr_AnalogAndHeaderEvents()
    {
        var doc = (C3dDocument)C3dFile.Read(PathOf("Eb015pr.c3d")).SourceDocument!;
        Assert.Equal(64, doc.AnalogValuesPerFrame);
        Assert.Equal(4, doc.AnalogSamplesPerFrame);
        float[] first = [2110, 2048, 2076, 2101, 2056, 2072, 2024, 2042, 2074, 2048, 2090, 2064, 2053, 2086, 1909, 1827];
        Assert.Equal(first, doc.AnalogFrame(0)[..16].ToArray());
        Assert.Equal([2055f, 2085f, 2046f, 2000f], doc.AnalogFrame(449)[60..].ToArray());
        Assert.Equal(3, doc.Events.Count);
        Assert.Equal(["RIC", "RHS", "RTO"], doc.Events.Select(e => e.Label));
        Assert.Equal(2.72f, doc.Events[0].TimeSeconds);
        Assert.Equal("elizabeth baumgartner", doc.Parameters.Find("SUBJECT", "NAME")!.GetText());
    }

    [Fact]
    public void Read_WalkingOptiTrack_DecInt16TimesScaleInMillimetres()
    {
        var take = C3dFile.Read(PathOf("walkingOptiTrack.c3d"));
        var doc = (C3dDocument)take.SourceDocument!;
        Assert.Equal(C3dProcessorType.Dec, doc.Processor);
        Assert.False(doc.IsFloat);
        var scale = (double)0.14490029215812683f;
        var p = take.Get(0, 0);
        Assert.Equal(129 * scale * 0.001, p.X, 12);
        Assert.Equal(739 * scale * 0.001, p.Y, 12);
        Assert.Equal(196 * scale * 0.001, p.Z, 12);
        var q = take.Get(100, 5);
        Assert.Equal(198 * scale * 0.001, q.X, 12);
        Assert.Equal(865 * scale * 0.001, q.Y, 12);
        Assert.Equal(1736 * scale * 0.001, q.Z, 12);
    }

    private sealed record Expected(
        double Rate, int Frames, int Markers, int FirstFrame, LengthUnit Unit, float Scale, int AnalogChannels, UpAxis Up,
        string[] FirstLabels, GapStats Gaps);
}
