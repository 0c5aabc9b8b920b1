using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class RigidBodySolverLeaveOneOutTests
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 3, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 9));

    [Fact]
    public void LeaveOneOut_VisitsEveryMarkerInTurn_AndIsSmallOnARigidFrame()
    {
        var take = Clean.Value;
        var solver = new RigidBodySolver(CalibratedFigure.Model, take.MarkerNames);
        var seen = new bool[take.MarkerCount];
        for (var round = 0; round < 12; round++)
        {
            solver.Solve(take.Frame(100), [], [], []);
            var perSegment = new int[solver.SegmentCount];
            for (var i = 0; i < take.MarkerCount; i++)
            {
                var d = solver.LeaveOneOutDeviationMetres[i];
                if (double.IsNaN(d))
                {
                    continue;
                }
                seen[i] = true;
                perSegment[solver.SegmentOfMarker[i]]++;
                Assert.True(d < 0.006, $"{take.MarkerNames[i]}: {d * 1000:F2} mm");
            }
            Assert.All(perSegment, c => Assert.True(c <= 1));
        }
        for (var i = 0; i < take.MarkerCount; i++)
        {
            var s = solver.SegmentOfMarker[i];
            if (s >= 0 && solver.MarkerCount(s) >= 2)
            {
                Assert.True(seen[i], take.MarkerNames[i]);
            }
        }
    }

    [Fact]
    public void LeaveOneOut_OfADisplacedMarker_ShowsTheWholeDisplacement_WhereTheInFitDeviationHidesPart()
    {
        var take = Clean.Value;
        var solver = new RigidBodySolver(CalibratedFigure.Model, take.MarkerNames);
        var frame = take.Frame(200).ToArray();
        var m = take.IndexOf("LShank2");
        var clean = frame[m];
        frame[m] = clean + new Vec3(0.006, 0, 0);
        var loo = double.NaN;
        var inFit = double.NaN;
        for (var round = 0; round < 12 && double.IsNaN(loo); round++)
        {
            solver.Solve(frame, [], [], []);
            loo = solver.LeaveOneOutDeviationMetres[m];
            inFit = solver.DeviationMetres[m];
        }
        Assert.False(double.IsNaN(loo));
        Assert.True(loo > inFit, $"leave-one-out {loo * 1000:F2} mm, in fit {inFit * 1000:F2} mm");
        Assert.InRange(loo, 0.0045, 0.0085);
    }
}
