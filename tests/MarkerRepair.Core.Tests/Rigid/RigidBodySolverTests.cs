using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class RigidBodySolverTests
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 6, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 9));

    private static RigidBodySolver NewSolver() => new(CalibratedFigure.Model, Clean.Value.MarkerNames);

    [Fact]
    public void Solve_CleanFrame_TracksEverySegment_PredictsEveryMarker_AndFindsTheJoints()
    {
        var take = Clean.Value;
        var solver = NewSolver();
        var figure = CalibratedFigure.Figure;
        var poses = new RigidTransform[figure.SegmentCount];
        for (var f = 0; f < 200; f += 10)
        {
            solver.Solve(take.Frame(f), [], [], []);
            for (var s = 0; s < solver.SegmentCount; s++)
            {
                Assert.Equal(SegmentFitQuality.Full, solver.Quality[s]);
            }
            for (var i = 0; i < take.MarkerCount; i++)
            {
                Assert.False(solver.MisTracked[i]);
                Assert.True(solver.DeviationMetres[i] < 0.003, $"marker {take.MarkerNames[i]}: {solver.DeviationMetres[i] * 1000:F2} mm");
            }
            figure.Poses(f / take.FrameRateHz, poses);
            var model = CalibratedFigure.Model;
            for (var j = 0; j < model.Joints.Count; j++)
            {
                var child = Enumerable.Range(0, 13).Single(i => ArticulatedFigure.SegmentName(i) == model.Joints[j].Child);
                Assert.True((solver.JointCentres[j] - poses[child].Translation).Length < 0.005, model.Joints[j].Name);
            }
        }
    }

    [Fact]
    public void Solve_MissingMarker_IsPredictedFromItsTemplate()
    {
        var take = Clean.Value;
        var solver = NewSolver();
        var frame = take.Frame(300).ToArray();
        var truth = frame[take.IndexOf("LShank2")];
        frame[take.IndexOf("LShank2")] = Vec3.Missing;
        frame[take.IndexOf("Pelvis4")] = Vec3.Missing;
        solver.Solve(frame, [], [], []);
        Assert.True((solver.Predicted[take.IndexOf("LShank2")] - truth).Length < 0.003);
        Assert.True((solver.Predicted[take.IndexOf("Pelvis4")] - take.Get(300, take.IndexOf("Pelvis4"))).Length < 0.003);
        Assert.True(double.IsNaN(solver.DeviationMetres[take.IndexOf("LShank2")]));
    }

    [Theory]
    [InlineData("Pelvis2", 0.040)]
    [InlineData("Torso1", 0.120)]
    [InlineData("LShank2", 0.030)]
    [InlineData("RFoot3", 0.060)]
    [InlineData("Head1", 0.150)]
    public void Solve_DisplacedMarker_IsFlaggedAsMisTrack_AndItsPredictionIsRight(string marker, double displacementMetres)
    {
        var take = Clean.Value;
        var solver = NewSolver();
        for (var f = 0; f < 50; f++)
        {
            solver.Solve(take.Frame(f), [], [], []); // builds the rotation priors
        }
        var frame = take.Frame(50).ToArray();
        var index = take.IndexOf(marker);
        var truth = frame[index];
        frame[index] = truth + new Vec3(0.6, -0.48, 0.64) * displacementMetres;
        solver.Solve(frame, [], [], []);
        for (var i = 0; i < take.MarkerCount; i++)
        {
            Assert.True(solver.MisTracked[i] == (i == index), $"{take.MarkerNames[i]}: flagged {solver.MisTracked[i]}, deviation {solver.DeviationMetres[i] * 1000:F1} mm");
        }
        Assert.True((solver.Predicted[index] - truth).Length < 0.003, $"prediction off by {(solver.Predicted[index] - truth).Length * 1000:F1} mm");
        Assert.True(solver.RmsResidualMetres[solver.SegmentOfMarker[index]] < 0.002);
    }

    [Fact]
    public void Solve_SegmentWithTwoMarkersLeft_IsCompletedByItsParentsJoint()
    {
        var take = Clean.Value;
        var solver = NewSolver();
        for (var f = 0; f < 100; f++)
        {
            solver.Solve(take.Frame(f), [], [], []);
        }
        var frame = take.Frame(100).ToArray();
        var index = take.IndexOf("LFArm1");
        frame[index] = Vec3.Missing;
        solver.Solve(frame, [], [], []);
        var segment = solver.SegmentOfMarker[index];
        Assert.Equal(SegmentFitQuality.Partial, solver.Quality[segment]);
        var error = (solver.Predicted[index] - take.Get(100, index)).Length;
        Assert.True(error < 0.004, $"{error * 1000:F1} mm");
    }

    [Fact]
    public void Solve_LearnsAMarkerWithoutCalibratedPosition()
    {
        var model = CalibratedFigure.Model;
        var json = model.ToJson();
        var line = json.Split('\n').Single(l => l.Contains("\"name\": \"Torso2\"", StringComparison.Ordinal));
        var uncalibrated = Core.Model.BodyModel.FromJson(json.Replace(line, "        { \"name\": \"Torso2\", \"position\": null" + (line.TrimEnd().EndsWith(',') ? " }," : " }"), StringComparison.Ordinal), "edited.json");
        var take = Clean.Value;
        var solver = new RigidBodySolver(uncalibrated, take.MarkerNames);
        var index = take.IndexOf("Torso2");
        solver.Solve(take.Frame(0), [], [], []);
        Assert.False(solver.Predicted[index].IsValid);
        for (var f = 0; f < 100; f++)
        {
            solver.Solve(take.Frame(f), [], [], []);
        }
        var frame = take.Frame(200).ToArray();
        frame[index] = Vec3.Missing;
        solver.Solve(frame, [], [], []);
        Assert.True((solver.Predicted[index] - take.Get(200, index)).Length < 0.003);
    }

    [Fact]
    public void Solve_AllocatesNothingPerFrame()
    {
        var take = Clean.Value;
        var solver = NewSolver();
        var frame = take.Frame(10).ToArray();
        frame[3] = Vec3.Missing;
        frame[20] += new Vec3(0.05, 0, 0);
        var weights = new double[take.MarkerCount];
        Array.Fill(weights, 1.0);
        var predicted = take.Frame(10).ToArray();
        var predictedWeights = new double[take.MarkerCount];
        Array.Fill(predictedWeights, 0.1);
        solver.Solve(frame, weights, predicted, predictedWeights);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 200; i++)
            {
                solver.Solve(frame, weights, predicted, predictedWeights);
            }
        });
        Assert.Equal(0, allocated);
    }
}
