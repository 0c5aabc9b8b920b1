using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class RigidBodySolverLeaveOneOutTests
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 3, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 9));

    [Fact]
    public void LeaveOneOut_OneMarkerPerFrame_VisitsEveryMarkerInTurn_AndIsSmallOnARigidFrame()
    {
        var take = Clean.Value;
        var solver = new RigidBodySolver(CalibratedFigure.Model, take.MarkerNames);
        var seen = new bool[take.MarkerCount];
        var largest = 0;
        for (var s = 0; s < solver.SegmentCount; s++)
        {
            largest = Math.Max(largest, solver.MarkerCount(s));
        }
        // Segments take turns (one per frame), and within a segment its markers: every one within segments x markers.
        var rounds = solver.SegmentCount * largest;
        for (var round = 0; round < rounds; round++)
        {
            solver.Solve(take.Frame(100), [], [], []);
            var perFrame = 0;
            for (var i = 0; i < take.MarkerCount; i++)
            {
                var d = solver.LeaveOneOutDeviationMetres[i];
                if (double.IsNaN(d))
                {
                    continue;
                }
                seen[i] = true;
                perFrame++;
                Assert.True(d < 0.006, $"{take.MarkerNames[i]}: {d * 1000:F2} mm");
            }
            Assert.Equal(1, perFrame);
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
        for (var round = 0; round < 200 && double.IsNaN(loo); round++)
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
