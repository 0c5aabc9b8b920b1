using MarkerRepair.Core.Evaluation;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Evaluation;

public sealed class MarkerGroupingTests
{
    // The tennis serve's labels as the C3D stores them (sorted, with the subject prefix, some space-padded).
    private static readonly string[] TennisServe =
    [
        "Derrick:C7  ", "Derrick:CLAV", "Derrick:LANK", "Derrick:LASI", "Derrick:LBHD", "Derrick:LELB", "Derrick:LFHD",
        "Derrick:LFIN", "Derrick:LFRM", "Derrick:LHEE", "Derrick:LKNE", "Derrick:LPSI", "Derrick:LSHO", "Derrick:LTHI",
        "Derrick:LTIB", "Derrick:LTOE", "Derrick:LUPA", "Derrick:LWRA", "Derrick:LWRB", "Derrick:RANK", "Derrick:RASI",
        "Derrick:RBAK", "Derrick:RBHD", "Derrick:RELB", "Derrick:RFHD", "Derrick:RFIN", "Derrick:RFRM", "Derrick:RHEE",
        "Derrick:RKNE", "Derrick:RPSI", "Derrick:RSHO", "Derrick:RTHI", "Derrick:RTIB", "Derrick:RTOE", "Derrick:RUPA",
        "Derrick:RWRA", "Derrick:RWRB", "Derrick:STRN", "Derrick:T10  ",
    ];

    private static HashSet<string> Members(IReadOnlyList<MarkerGroup> groups, string name, string[] labels) =>
        [.. groups.Single(g => g.Name == name).Markers.Select(i => labels[i].Trim()[(labels[i].IndexOf(':') + 1)..])];

    [Fact]
    public void ByName_PlugInGait_GroupsTheConventional39IntoThirteenSegments()
    {
        var groups = MarkerGrouping.ByName(TennisServe);
        Assert.Equal(13, groups.Count);
        Assert.Equal(39, groups.Sum(g => g.Markers.Count));
        Assert.Equal(39, groups.SelectMany(g => g.Markers).Distinct().Count());
        Assert.Equal(["LFHD", "RFHD", "LBHD", "RBHD"], Members(groups, "Head", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["C7", "T10", "CLAV", "STRN", "RBAK"], Members(groups, "Thorax", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["LASI", "RASI", "LPSI", "RPSI"], Members(groups, "Pelvis", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["LSHO", "LUPA", "LELB"], Members(groups, "LUpperArm", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["RFRM", "RWRA", "RWRB", "RFIN"], Members(groups, "RForearm", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["LTHI", "LKNE"], Members(groups, "LThigh", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["RTIB", "RANK"], Members(groups, "RShank", TennisServe), HashSet<string>.CreateSetComparer());
        Assert.Equal(["LHEE", "LTOE"], Members(groups, "LFoot", TennisServe), HashSet<string>.CreateSetComparer());
    }

    [Fact]
    public void ByName_MotiveBaseline_MatchesTheSyntheticFiguresSegments()
    {
        var figure = SyntheticCapture.DescribeFigure();
        var groups = MarkerGrouping.ByName(figure.MarkerNames);
        Assert.Equal(figure.SegmentCount, groups.Count);
        for (var s = 0; s < figure.SegmentCount; s++)
        {
            Assert.Equal(figure.SegmentNames[s], groups[s].Name);
            Assert.Equal(figure.MarkerGroups[s], groups[s].Markers);
        }
    }

    [Fact]
    public void ByName_KeepsSubjectsApart_AndIgnoresUnknownNames()
    {
        string[] names = ["A:LASI", "A:RASI", "B:LASI", "B:RASI", "A:LPSI", "Unlabeled 1001", "B:Marker7"];
        var groups = MarkerGrouping.ByName(names);
        Assert.Equal(2, groups.Count);
        Assert.Equal("A:Pelvis", groups[0].Name);
        Assert.Equal([0, 1, 4], groups[0].Markers);
        Assert.Equal("B:Pelvis", groups[1].Name);
        Assert.Equal([2, 3], groups[1].Markers);
        Assert.Null(MarkerGrouping.SegmentOf("Unlabeled 1001"));
        Assert.Equal("LThigh", MarkerGrouping.SegmentOf("  skeleton:lkneeout "));
        Assert.Equal("RFoot", MarkerGrouping.SegmentOf("RTOE"));
        Assert.Equal("RFoot", MarkerGrouping.SegmentOf("RToe"));
    }

    [Fact]
    public void ByDistanceVariance_RecoversTheSyntheticFiguresSegments_WithoutNames()
    {
        var result = SyntheticCapture.Generate(new SynthOptions { Seconds = 40, RateHz = 60, Corrupt = false, Seed = 3 });
        var anonymous = Anonymise(result.Truth);
        var groups = MarkerGrouping.ByDistanceVariance(anonymous);
        var expected = result.Figure.MarkerGroups.Select(g => string.Join(",", g)).OrderBy(s => s, StringComparer.Ordinal).ToList();
        var actual = groups.Select(g => string.Join(",", g.Markers)).OrderBy(s => s, StringComparer.Ordinal).ToList();
        Assert.Equal(expected, actual);
        Assert.Equal("cluster1", groups[0].Name);
    }

    [Fact]
    public void ByDistanceVariance_IsRobustToTheCorruptionsOfASyntheticCapture()
    {
        // Occlusions, spikes of up to 150 mm and swaps: the interquartile spread ignores them.
        var result = SyntheticCapture.Generate(new SynthOptions { Seconds = 40, RateHz = 60, Seed = 5, SpikesPerMinute = 40, SwapsPerMinute = 6 });
        var groups = MarkerGrouping.ByDistanceVariance(Anonymise(result.Corrupted));
        var expected = result.Figure.MarkerGroups.Select(g => string.Join(",", g)).OrderBy(s => s, StringComparer.Ordinal).ToList();
        var actual = groups.Select(g => string.Join(",", g.Markers)).OrderBy(s => s, StringComparer.Ordinal).ToList();
        Assert.Equal(expected, actual);
    }

    [Fact]
    public void Resolve_FallsBackToClustering_WhenNamesAreUnknown_AndPlacesStrayMarkers()
    {
        var result = SyntheticCapture.Generate(new SynthOptions { Seconds = 30, RateHz = 60, Corrupt = false, Seed = 4 });
        var anonymous = Anonymise(result.Truth);
        Assert.Equal(result.Figure.SegmentCount, MarkerGrouping.Resolve(anonymous).Count);

        // One marker with an unknown name among known ones joins its rigid group.
        var names = result.Truth.MarkerNames.ToArray();
        var stray = result.Truth.IndexOf("Skeleton:LShin");
        names[stray] = "Skeleton:Marker42";
        var renamed = Rename(result.Truth, names);
        var groups = MarkerGrouping.Resolve(renamed);
        var shank = groups.Single(g => g.Name == "LShank");
        Assert.Contains(stray, shank.Markers);
        Assert.Equal(result.Figure.MarkerGroups[result.Figure.SegmentIndexOf("LShank")], shank.Markers);
    }

    private static Take Anonymise(Take take)
    {
        var names = new string[take.MarkerCount];
        for (var m = 0; m < names.Length; m++)
        {
            names[m] = "M" + m;
        }
        return Rename(take, names);
    }

    private static Take Rename(Take take, string[] names)
    {
        var copy = new Take(take.FrameRateHz, take.FirstFrame, names, take.FrameCount);
        Array.Copy(take.Positions, copy.Positions, take.Positions.Length);
        return copy;
    }

    [Fact]
    public void DistanceSpread_IsZeroForARigidPair_AndInfiniteWithoutCommonFrames()
    {
        var take = new Take(100, 0, ["a", "b", "c"], 50);
        for (var f = 0; f < 50; f++)
        {
            take.Set(f, 0, new Vec3(f * 0.01, 0, 0));
            take.Set(f, 1, new Vec3(f * 0.01 + 0.1, 0, 0));
            take.Set(f, 2, f < 25 ? Vec3.Missing : new Vec3(0, f * 0.01, 0));
        }
        for (var f = 25; f < 50; f++)
        {
            take.Set(f, 0, Vec3.Missing);
            take.Set(f, 1, Vec3.Missing);
        }
        var std = MarkerGrouping.DistanceSpreadMm(take);
        Assert.Equal(0, std[0 * 3 + 1], 9);
        Assert.Equal(double.PositiveInfinity, std[0 * 3 + 2]);
        var groups = MarkerGrouping.ByDistanceVariance(take);
        Assert.Equal(2, groups.Count);
        Assert.Equal([0, 1], groups[0].Markers);
        Assert.Equal([2], groups[1].Markers);
    }
}
