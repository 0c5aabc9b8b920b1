using System.Diagnostics;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Rigid;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Model;

public sealed class BodyModelCalibrationTests(ITestOutputHelper output)
{
    private static (ArticulatedFigure Figure, Takes.Take Take, BodyModel Model) Gappy => (CalibratedFigure.Figure, CalibratedFigure.Take, CalibratedFigure.Model);

    [Fact]
    public void Calibrate_RecoversTheFiguresSegmentsExactly_WithNoiseAndGaps()
    {
        var (figure, _, model) = Gappy;
        Assert.Equal(figure.SegmentCount, model.Segments.Count);
        for (var s = 0; s < figure.SegmentCount; s++)
        {
            var expected = new SortedSet<string>();
            for (var i = 0; i < figure.MarkerNames.Count; i++)
            {
                if (figure.SegmentOfMarker[i] == s)
                {
                    expected.Add(figure.MarkerNames[i]);
                }
            }
            var seg = Assert.Single(model.Segments, x => x.Markers.Any(m => m.Name == expected.First()));
            Assert.Equal(expected, new SortedSet<string>(seg.Markers.Select(m => m.Name)));
            Assert.Equal(ArticulatedFigure.SegmentName(s), seg.Name);
        }
    }

    [Fact]
    public void Calibrate_WithGivenSegmentCount_CutsTheTreeThere()
    {
        var (_, take, _) = Gappy;
        var model = BodyModel.Calibrate(take, new CalibrationOptions { Segments = 13, MaxFrames = 800 });
        Assert.Equal(13, model.Segments.Count);
        var coarse = BodyModel.Calibrate(take, new CalibrationOptions { Segments = 5, MaxFrames = 800 });
        Assert.Equal(5, coarse.Segments.Count);
        Assert.Equal(take.MarkerCount, coarse.Segments.Sum(s => s.Markers.Count));
    }

    [Fact]
    public void Calibrate_DerivesTheSkeletonTreeRootedAtThePelvis()
    {
        var (_, _, model) = Gappy;
        for (var s = 0; s < model.Segments.Count; s++)
        {
            var name = model.Segments[s].Name;
            var truthIndex = Enumerable.Range(0, 13).Single(i => ArticulatedFigure.SegmentName(i) == name);
            var truthParent = ArticulatedFigure.Parent(truthIndex);
            Assert.Equal(truthParent < 0 ? null : ArticulatedFigure.SegmentName(truthParent), model.ParentOf(name));
        }
        Assert.Equal(12, model.Joints.Count);
    }

    [Fact]
    public void Calibrate_MarkerTemplatesMatchTheTruthUpToARigidTransform_AndSpreadsAreNoiseSized()
    {
        var (figure, _, model) = Gappy;
        for (var s = 0; s < figure.SegmentCount; s++)
        {
            var seg = model.Segments.Single(x => x.Name == ArticulatedFigure.SegmentName(s));
            var truth = new Vec3[seg.Markers.Count];
            var local = new Vec3[seg.Markers.Count];
            for (var m = 0; m < seg.Markers.Count; m++)
            {
                truth[m] = figure.MarkerLocal(s, m);
                local[m] = seg.Markers[m].LocalPositionMetres;
                Assert.InRange(seg.Markers[m].SpreadMetres, 0.0001, 0.0015);
            }
            Assert.True(HornSolver.TrySolve(local, truth, [], out var fit));
            Assert.True(fit.RmsResidualMetres < 0.0005, $"{seg.Name}: template RMS {fit.RmsResidualMetres * 1000:F3} mm");
            // The local origin is the marker centroid.
            var centroid = local.Aggregate(Vec3.Zero, (a, b) => a + b) / local.Length;
            Assert.True(centroid.Length < 1e-9);
        }
    }

    [Fact]
    public void Calibrate_JointCentresFollowTheTrueJoints_AndBonesHaveTheTrueLengths()
    {
        var (figure, take, model) = Gappy;
        var poses = new RigidTransform[figure.SegmentCount];
        foreach (var joint in model.Joints)
        {
            var parent = model.Segments[model.IndexOfSegment(joint.Parent)];
            var child = model.Segments[model.IndexOfSegment(joint.Child)];
            var childTruth = Enumerable.Range(0, 13).Single(i => ArticulatedFigure.SegmentName(i) == joint.Child);
            double sum = 0;
            var n = 0;
            for (var f = 0; f < take.FrameCount; f += 37)
            {
                if (!TryPose(take, f, parent, out var pp) || !TryPose(take, f, child, out var pc))
                {
                    continue;
                }
                figure.Poses(f / take.FrameRateHz, poses);
                var truth = poses[childTruth].Translation;
                sum += (pp.Apply(joint.CentreInParentMetres) - truth).LengthSquared + (pc.Apply(joint.CentreInChildMetres) - truth).LengthSquared;
                n += 2;
            }
            var rms = Math.Sqrt(sum / n);
            output.WriteLine($"{joint.Name}: joint centre RMS error {rms * 1000:F2} mm, SCoRE residual {joint.ResidualMetres * 1000:F2} mm");
            Assert.True(rms < 0.004, $"{joint.Name}: joint centre RMS error {rms * 1000:F2} mm");
            Assert.True(joint.ResidualMetres < 0.003, $"{joint.Name}: residual {joint.ResidualMetres * 1000:F2} mm");
        }
        // Thigh: hip to knee = 0.42 m; upper arm: shoulder to elbow = 0.30 m.
        Assert.Equal(0.42, model.Bones.Single(b => b.Segment == "LThigh").LengthMetres, 0.005);
        Assert.Equal(0.42, model.Bones.Single(b => b.Segment == "RShank").LengthMetres, 0.005);
        Assert.Equal(0.30, model.Bones.Single(b => b.Segment == "LUArm").LengthMetres, 0.005);
        Assert.Equal(0.20, model.Bones.Single(b => b.Segment == "Pelvis" && b.FromJoint == "Pelvis-LThigh" && b.ToJoint == "Pelvis-RThigh").LengthMetres, 0.005);
    }

    [Fact]
    public void Calibrate_FiveMinutesAt120Hz_41Markers_TakesUnderTenSeconds()
    {
        var figure = new ArticulatedFigure(seed: 3);
        var take = figure.MakeTake(seconds: 300, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0.02, seed: 4);
        Assert.Equal(41, take.MarkerCount);
        var watch = Stopwatch.StartNew();
        var model = BodyModel.Calibrate(take);
        watch.Stop();
        output.WriteLine($"calibrate: 36000 frames x 41 markers in {watch.Elapsed.TotalSeconds:F2} s");
        Assert.True(watch.Elapsed.TotalSeconds < 10, $"calibrate took {watch.Elapsed.TotalSeconds:F2} s");
        Assert.Equal(13, model.Segments.Count);
        Assert.Equal(12, model.Joints.Count);
    }

    [Fact]
    public void Calibrate_WithFixedGroups_KeepsTheirNames_AndRejectsUnknownMarkers()
    {
        var (_, take, model) = Gappy;
        var groups = model.Segments.Select((s, i) => new MarkerGroup("G" + i, s.Markers.Select(m => m.Name).ToList())).ToList();
        var refit = BodyModel.Calibrate(take, new CalibrationOptions { Groups = groups, MaxFrames = 600 });
        Assert.Equal(groups.Select(g => g.Name), refit.Segments.Select(s => s.Name));
        Assert.Equal(12, refit.Joints.Count);

        var bad = new List<MarkerGroup> { new("X", ["Pelvis1", "Nope"]) };
        var e = Assert.Throws<ArgumentException>(() => BodyModel.Calibrate(take, new CalibrationOptions { Groups = bad }));
        Assert.Contains("Groups[0]", e.Message, StringComparison.Ordinal);
        Assert.Contains("'Nope'", e.Message, StringComparison.Ordinal);
    }

    internal static bool TryPose(Takes.Take take, int frame, BodySegment segment, out RigidTransform pose)
    {
        var template = segment.Markers.Select(m => m.LocalPositionMetres).ToArray();
        var measured = segment.Markers.Select(m => take.Get(frame, take.IndexOf(m.Name))).ToArray();
        var ok = HornSolver.TrySolve(template, measured, [], out var fit);
        pose = fit.Pose;
        return ok;
    }
}
