using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Skeleton;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Skeleton;

/// <summary>The skeleton's trial placement of tracked segments, and the SD it makes the stage offer.</summary>
public sealed class SkeletonPlacementErrorTests(ITestOutputHelper output)
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 4, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 31));

    [Fact]
    public void TryPlaceTracked_PlacesATrackedSegmentNearItsMarkers_AndLeavesTheSolverAsItWas()
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var rigid = new RigidBodySolver(model, take.MarkerNames);
        var skeleton = new SkeletonSolver(rigid);
        var shank = model.IndexOfSegment("LShank");
        var placed = new Vec3[take.MarkerCount];
        double squares = 0;
        var n = 0;
        for (var f = 0; f < 240; f++)
        {
            var frame = take.Frame(f).ToArray();
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
            var before = skeleton.Poses[shank];
            var ok = skeleton.TryPlaceTracked(shank, out var pose);
            Assert.Equal(before, skeleton.Poses[shank]);
            Assert.False(skeleton.Placed[shank]);
            if (f < 12)
            {
                continue; // no relative rotation of a prior-horizon ago yet
            }
            Assert.True(ok, $"frame {f}");
            Array.Fill(placed, Vec3.Missing);
            skeleton.PlaceMarkers(shank, pose, placed);
            for (var i = 0; i < take.MarkerCount; i++)
            {
                if (rigid.SegmentOfMarker[i] == shank)
                {
                    squares += (placed[i] - frame[i]).LengthSquared;
                    n++;
                }
                else
                {
                    Assert.False(placed[i].IsValid);
                }
            }
        }
        var rms = Math.Sqrt(squares / n);
        output.WriteLine($"LShank trial placement RMS {rms * 1000:F1} mm over {n} samples");
        Assert.True(n > 0);
        Assert.InRange(rms, 1e-4, 0.015);
    }

    [Fact]
    public void TryPlaceTracked_NeighbourHidden_RefusesAndKeepsTheHiddenNeighbourPlaced()
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var rigid = new RigidBodySolver(model, take.MarkerNames);
        var skeleton = new SkeletonSolver(rigid);
        var thigh = model.IndexOfSegment("LThigh");
        var shank = model.IndexOfSegment("LShank");
        for (var f = 0; f < 60; f++)
        {
            var frame = take.Frame(f).ToArray();
            if (f >= 40)
            {
                for (var i = 0; i < frame.Length; i++)
                {
                    if (rigid.SegmentOfMarker[i] == thigh)
                    {
                        frame[i] = Vec3.Missing;
                    }
                }
            }
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
        }
        Assert.True(skeleton.Placed[thigh]);
        var thighPose = skeleton.Poses[thigh];
        Assert.False(skeleton.TryPlaceTracked(shank, out var pose));
        Assert.False(pose.IsValid);
        Assert.False(skeleton.TryPlaceTracked(thigh, out _)); // hidden itself
        Assert.True(skeleton.Placed[thigh]);
        Assert.Equal(thighPose, skeleton.Poses[thigh]);
    }

    [Fact]
    public void Session_HiddenSegment_SkeletonSd_IsAtLeastThePlacementErrorSeen()
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var stages = BodyModelStages.Create(model, take.MarkerNames);
        var skeletonStage = stages.OfType<SkeletonStage>().Single();
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default with { FeedStageEstimatesToFilter = false }, stages);
        var frame = session.CreateFrame();
        var shank = model.Segments[model.IndexOfSegment("RShank")].Markers.Select(m => take.IndexOf(m.Name)).ToArray();
        Assert.True(double.IsNaN(skeletonStage.PlacementSdMetres(shank[0])));
        var skeletonSamples = 0;
        for (var f = 0; f < 360; f++)
        {
            frame.FrameNumber = f;
            frame.ClearAnonymous();
            for (var m = 0; m < take.MarkerCount; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            var hidden = f >= 300;
            if (hidden)
            {
                foreach (var m in shank)
                {
                    frame.SetMissing(m);
                }
            }
            session.Process(frame);
            if (!hidden)
            {
                continue;
            }
            foreach (var m in shank)
            {
                var placementSd = skeletonStage.PlacementSdMetres(m);
                Assert.False(double.IsNaN(placementSd));
                if (frame.Provenance[m] == SampleProvenance.Skeleton)
                {
                    Assert.True(frame.SdMetres[m] >= placementSd, $"frame {f}: offered {frame.SdMetres[m]} below the placement error {placementSd}");
                    skeletonSamples++;
                }
            }
        }
        output.WriteLine($"RShank placement SD {skeletonStage.PlacementSdMetres(shank[0]) * 1000:F2} mm; skeleton samples {skeletonSamples}");
        Assert.True(skeletonSamples > 100);
    }
}
