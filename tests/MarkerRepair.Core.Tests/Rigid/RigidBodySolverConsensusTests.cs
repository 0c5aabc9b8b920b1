using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>
/// The consensus rule of <see cref="RigidBodySolver"/>: after the mis-track search, a segment fit that fewer than
/// half of its measured markers still agree with fails (the template is wrong for this pose) instead of fitting
/// the few that happen to agree; with half or more agreeing, the others are flagged as mis-tracks and the fit
/// stands. And <see cref="RigidBodySolver.TwistObserved"/>: true for a fit that determined the whole rotation.
/// </summary>
public sealed class RigidBodySolverConsensusTests
{
    private static readonly Vec3[] Template =
    [
        new(0.10, 0.00, 0.00), new(-0.08, 0.06, 0.01), new(0.02, -0.09, 0.03),
        new(0.04, 0.05, -0.09), new(-0.06, -0.04, -0.06), new(0.00, 0.08, 0.07),
    ];

    private static readonly string[] Names = ["P1", "P2", "P3", "P4", "P5", "P6"];

    /// <summary>Large displacements, each in its own direction (60 to 120 mm): no two displaced markers agree.</summary>
    private static readonly Vec3[] Displacements =
    [
        new(0.06, 0.00, 0.00), new(0.00, -0.09, 0.02), new(-0.05, 0.05, 0.08), new(0.03, 0.10, -0.06), new(-0.07, -0.06, -0.05),
    ];

    private static BodyModel PlateModel()
    {
        var markers = new List<SegmentMarker>();
        for (var m = 0; m < Template.Length; m++)
        {
            markers.Add(new SegmentMarker(Names[m], Template[m], 0.0005));
        }
        return new BodyModel([new BodySegment("Plate", markers, RigidTransform.Identity)], []);
    }

    private static RigidTransform Pose(int f) =>
        new(Quat.FromAxisAngle(new Vec3(0.2, 1, -0.3).Normalized(), 0.02 * f).Normalized(), new Vec3(0.5 + (0.002 * f), 1.0, 0.2));

    private static Vec3[] Measured(int f)
    {
        var pose = Pose(f);
        var result = new Vec3[Template.Length];
        for (var m = 0; m < Template.Length; m++)
        {
            result[m] = pose.Apply(Template[m]);
        }
        return result;
    }

    /// <summary>A solver that has tracked the plate for a few frames (its rotation prior set), then solves frame 10
    /// with the markers <paramref name="displaced"/> moved far (each its own way).</summary>
    private static (RigidBodySolver Solver, Vec3[] Truth) SolveWithDisplaced(params int[] displaced)
    {
        var solver = new RigidBodySolver(PlateModel(), Names);
        for (var f = 0; f < 10; f++)
        {
            solver.Solve(Measured(f), [], [], []);
            Assert.Equal(SegmentFitQuality.Full, solver.Quality[0]);
        }
        var truth = Measured(10);
        var frame = (Vec3[])truth.Clone();
        for (var k = 0; k < displaced.Length; k++)
        {
            frame[displaced[k]] += Displacements[k];
        }
        solver.Solve(frame, [], [], []);
        return (solver, truth);
    }

    [Theory]
    [InlineData(0, 1, 2, 3)]
    [InlineData(2, 3, 4, 5)]
    [InlineData(0, 2, 3, 5)]
    public void Solve_FourOfSixFarOff_FailsTheSegment_InsteadOfFittingTheTwoThatAgree(int a, int b, int c, int d)
    {
        var (solver, _) = SolveWithDisplaced(a, b, c, d);
        Assert.Equal(SegmentFitQuality.None, solver.Quality[0]);
        Assert.False(solver.Poses[0].IsValid);
        Assert.False(solver.TwistObserved[0]);
        Assert.Equal(0, solver.MarkersUsed[0]);
        Assert.True(double.IsNaN(solver.RmsResidualMetres[0]));
        for (var m = 0; m < Names.Length; m++)
        {
            Assert.False(solver.MisTracked[m], string.Create(CultureInfo.InvariantCulture, $"{Names[m]} flagged"));
            Assert.False(solver.Predicted[m].IsValid, string.Create(CultureInfo.InvariantCulture, $"{Names[m]} predicted"));
        }
    }

    [Fact]
    public void Solve_OneOfSixFarOff_IsFlaggedMisTracked_AndTheFitIsFull()
    {
        var (solver, truth) = SolveWithDisplaced(0);
        Assert.Equal(SegmentFitQuality.Full, solver.Quality[0]);
        Assert.True(solver.TwistObserved[0]);
        Assert.Equal(5, solver.MarkersUsed[0]);
        for (var m = 0; m < Names.Length; m++)
        {
            Assert.Equal(m == 0, solver.MisTracked[m]);
        }
        Assert.True((solver.Predicted[0] - truth[0]).Length < 1e-6, "the flagged marker's prediction is its true place");
        Assert.True(solver.RmsResidualMetres[0] < 1e-6);
    }

    [Theory]
    [InlineData(1, 3, 5)]
    [InlineData(0, 2, 4)]
    [InlineData(3, 4, 5)]
    public void Solve_ThreeOfSixFarOff_HalfStillAgree_TheFitStands(int a, int b, int c)
    {
        // The boundary: 2 x kept == measured is not a minority. (Only where the greedy mis-track search finds the
        // three that agree: with markers 0, 1 and 2 displaced it drops a good marker first and the segment fails.)
        var (solver, truth) = SolveWithDisplaced(a, b, c);
        Assert.Equal(SegmentFitQuality.Full, solver.Quality[0]);
        Assert.Equal(3, solver.MarkersUsed[0]);
        for (var m = 0; m < Names.Length; m++)
        {
            Assert.Equal(m == a || m == b || m == c, solver.MisTracked[m]);
            Assert.True((solver.Predicted[m] - truth[m]).Length < 1e-6, Names[m]);
        }
    }

    [Fact]
    public void Solve_FourOfFiveMeasuredFarOff_Fails_ButOnlyMeasuredMarkersCount()
    {
        // Two of the six measured, both right: a fit (with the prior for the twist), not a minority.
        var solver = new RigidBodySolver(PlateModel(), Names);
        for (var f = 0; f < 10; f++)
        {
            solver.Solve(Measured(f), [], [], []);
        }
        var frame = Measured(10);
        for (var m = 2; m < Names.Length; m++)
        {
            frame[m] = Vec3.Missing;
        }
        solver.Solve(frame, [], [], []);
        Assert.Equal(SegmentFitQuality.Partial, solver.Quality[0]);
        Assert.False(solver.TwistObserved[0], "two markers cannot show the twist about their line");
        Assert.Equal(2, solver.MarkersUsed[0]);

        // Three measured: the whole rotation from the points.
        frame = Measured(11);
        for (var m = 3; m < Names.Length; m++)
        {
            frame[m] = Vec3.Missing;
        }
        solver.Solve(frame, [], [], []);
        Assert.Equal(SegmentFitQuality.Full, solver.Quality[0]);
        Assert.True(solver.TwistObserved[0]);

        // Five measured, four of them far off: one agrees, a minority.
        frame = Measured(12);
        frame[5] = Vec3.Missing;
        for (var m = 0; m < 4; m++)
        {
            frame[m] += Displacements[m];
        }
        solver.Solve(frame, [], [], []);
        Assert.Equal(SegmentFitQuality.None, solver.Quality[0]);
    }
}
