using MarkerRepair.Core.Model;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Model;

public sealed class SmallSegmentCalibrationTests
{
    /// <summary>The figure's take with some markers dropped and every label given an asset prefix ("LFArm:LFArm1").</summary>
    private static readonly Lazy<(Take Take, BodyModel Model)> Reduced = new(() =>
    {
        var full = CalibratedFigure.Figure.MakeTake(seconds: 20, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0.02, seed: 31);
        // LFArm keeps two markers, RFArm one.
        string[] dropped = ["LFArm3", "RFArm2", "RFArm3"];
        var keep = Enumerable.Range(0, full.MarkerCount).Where(i => !dropped.Contains(full.MarkerNames[i])).ToArray();
        var names = keep.Select(i => ArticulatedFigure.SegmentName(CalibratedFigure.Figure.SegmentOfMarker[i]) + ":" + full.MarkerNames[i]).ToArray();
        var take = new Take(full.FrameRateHz, full.FirstFrame, names, full.FrameCount);
        for (var f = 0; f < full.FrameCount; f++)
        {
            for (var k = 0; k < keep.Length; k++)
            {
                take.Set(f, k, full.Get(f, keep[k]));
            }
        }
        return (take, BodyModel.Calibrate(take));
    });

    [Fact]
    public void Calibrate_NamesSegmentsAfterTheirAsset()
    {
        var model = Reduced.Value.Model;
        Assert.Contains(model.Segments, s => s.Name == "LUArm");
        Assert.Contains(model.Segments, s => s.Name == "Pelvis");
    }

    [Fact]
    public void Calibrate_AttachesTwoAndOneMarkerSegments_ByASphereFit_AtTheTrueJoint()
    {
        var (take, model) = Reduced.Value;
        var figure = CalibratedFigure.Figure;
        Assert.Equal("LUArm", model.ParentOf("LFArm"));
        Assert.True(model.IndexOfSegment("RFArm") >= 0, string.Join(", ", model.Segments.Select(s => s.Name + "<-" + model.ParentOf(s.Name))));
        Assert.Equal("RUArm", model.ParentOf("RFArm"));
        Assert.Equal(2, model.Segments[model.IndexOfSegment("LFArm")].Markers.Count);
        Assert.Single(model.Segments[model.IndexOfSegment("RFArm")].Markers);

        // The elbow from the upper arm's pose matches the true elbow (the forearm's origin).
        var elbow = model.Joints.Single(j => j.Child == "LFArm");
        var upper = model.Segments[model.IndexOfSegment("LUArm")];
        var poses = new RigidTransform[figure.SegmentCount];
        double sum = 0;
        var n = 0;
        for (var f = 0; f < take.FrameCount; f += 23)
        {
            var template = upper.Markers.Select(m => m.LocalPositionMetres).ToArray();
            var measured = upper.Markers.Select(m => take.Get(f, take.IndexOf(m.Name))).ToArray();
            if (!HornSolver.TrySolve(template, measured, [], out var fit))
            {
                continue;
            }
            figure.Poses(f / take.FrameRateHz, poses);
            sum += (fit.Pose.Apply(elbow.CentreInParentMetres) - poses[4].Translation).LengthSquared;
            n++;
        }
        Assert.True(Math.Sqrt(sum / n) < 0.005, $"elbow RMS {Math.Sqrt(sum / n) * 1000:F1} mm");
        Assert.True(elbow.ResidualMetres < 0.003);
        // The forearm's two markers keep their distance to the joint in its template.
        var forearm = model.Segments[model.IndexOfSegment("LFArm")];
        foreach (var m in forearm.Markers)
        {
            var i = take.IndexOf(m.Name);
            var r = (m.LocalPositionMetres - elbow.CentreInChildMetres).Length;
            var f = Enumerable.Range(500, 500).First(x => take.Get(x, i).IsValid && upper.Markers.All(u => take.Get(x, take.IndexOf(u.Name)).IsValid));
            Assert.True(HornSolver.TrySolve(upper.Markers.Select(x => x.LocalPositionMetres).ToArray(), upper.Markers.Select(x => take.Get(f, take.IndexOf(x.Name))).ToArray(), [], out var fit));
            Assert.InRange((take.Get(f, i) - fit.Pose.Apply(elbow.CentreInParentMetres)).Length - r, -0.003, 0.003);
        }
    }

    [Fact]
    public void Solver_TracksATwoMarkerSegmentWithItsJoint()
    {
        var (take, model) = Reduced.Value;
        var solver = new RigidBodySolver(model, take.MarkerNames);
        var forearm = model.IndexOfSegment("LFArm");
        for (var f = 0; f < 200; f++)
        {
            solver.Solve(take.Frame(f), [], [], []);
        }
        Assert.Equal(SegmentFitQuality.Partial, solver.Quality[forearm]);
        Assert.True(solver.RmsResidualMetres[forearm] < 0.003);
    }
}
