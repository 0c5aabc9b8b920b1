using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Skeleton;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;
using MarkerRepair.Tests;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Skeleton;

public sealed class SkeletonSolverTests(ITestOutputHelper output)
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 8, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 10));

    [Theory]
    [InlineData(new[] { "LUArm" }, 0.045)]
    [InlineData(new[] { "LThigh", "LShank" }, 0.120)]
    [InlineData(new[] { "RShank" }, 0.030)]
    [InlineData(new[] { "Pelvis" }, 0.005)]
    [InlineData(new[] { "Torso" }, 0.010)]
    [InlineData(new[] { "LFoot" }, 0.090)]
    public void Solve_HiddenSegments_ArePlacedFromTheirNeighbours_KeepingBoneLengths(string[] hidden, double maxMarkerRmsMetres)
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var figure = CalibratedFigure.Figure;
        var rigid = new RigidBodySolver(model, take.MarkerNames);
        var skeleton = new SkeletonSolver(rigid);
        var hiddenSegments = hidden.Select(model.IndexOfSegment).ToArray();
        var truthPoses = new RigidTransform[figure.SegmentCount];
        double jointSquares = 0, markerSquares = 0, holdSquares = 0;
        int joints = 0, markers = 0;
        var lastSeen = new Vec3[take.MarkerCount];
        const int start = 240;
        const int length = 240; // two seconds hidden
        for (var f = 0; f < start + length; f++)
        {
            var frame = take.Frame(f).ToArray();
            if (f >= start)
            {
                for (var i = 0; i < frame.Length; i++)
                {
                    if (hiddenSegments.Contains(rigid.SegmentOfMarker[i]))
                    {
                        frame[i] = Vec3.Missing;
                    }
                }
            }
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
            if (f < start)
            {
                take.Frame(f).CopyTo(lastSeen);
                continue;
            }
            figure.Poses(f / take.FrameRateHz, truthPoses);
            foreach (var s in hiddenSegments)
            {
                Assert.True(skeleton.Placed[s], $"frame {f}: {model.Segments[s].Name} not placed");
                var pose = skeleton.Poses[s];
                // Joints shared with a tracked neighbour are pinned there.
                foreach (var j in Enumerable.Range(0, model.Joints.Count).Where(j => (rigid.JointParent[j] == s && !hiddenSegments.Contains(rigid.JointChild[j]))
                                                                                  || (rigid.JointChild[j] == s && !hiddenSegments.Contains(rigid.JointParent[j]))))
                {
                    var local = rigid.JointParent[j] == s ? rigid.CentreInParent[j] : rigid.CentreInChild[j];
                    var child = Enumerable.Range(0, 13).Single(i => ArticulatedFigure.SegmentName(i) == model.Joints[j].Child);
                    jointSquares += (pose.Apply(local) - truthPoses[child].Translation).LengthSquared;
                    joints++;
                }
                foreach (var bone in model.Bones.Where(b => b.Segment == model.Segments[s].Name))
                {
                    var from = model.Joints.Single(x => x.Name == bone.FromJoint);
                    var to = model.Joints.Single(x => x.Name == bone.ToJoint);
                    var a = pose.Apply(from.Child == bone.Segment ? from.CentreInChildMetres : from.CentreInParentMetres);
                    var b = pose.Apply(to.Child == bone.Segment ? to.CentreInChildMetres : to.CentreInParentMetres);
                    Assert.Equal(bone.LengthMetres, (a - b).Length, 9);
                }
            }
            for (var i = 0; i < frame.Length; i++)
            {
                if (hiddenSegments.Contains(rigid.SegmentOfMarker[i]))
                {
                    Assert.True(skeleton.Predicted[i].IsValid);
                    markerSquares += (skeleton.Predicted[i] - take.Get(f, i)).LengthSquared;
                    holdSquares += (lastSeen[i] - take.Get(f, i)).LengthSquared;
                    markers++;
                }
            }
        }
        var jointRms = Math.Sqrt(jointSquares / joints);
        var markerRms = Math.Sqrt(markerSquares / markers);
        var holdRms = Math.Sqrt(holdSquares / markers);
        output.WriteLine($"{string.Join("+", hidden)} hidden 2 s: pinned joint RMS {jointRms * 1000:F1} mm, marker RMS {markerRms * 1000:F1} mm (hold-last {holdRms * 1000:F1} mm)");
        Assert.True(jointRms < 0.005, $"pinned joint RMS {jointRms * 1000:F1} mm");
        Assert.True(markerRms < maxMarkerRmsMetres, $"marker RMS {markerRms * 1000:F1} mm");
        Assert.True(markerRms < 0.5 * holdRms, $"marker RMS {markerRms * 1000:F1} mm against hold-last {holdRms * 1000:F1} mm");
    }

    [Fact]
    public void Solve_AllocatesNothingPerFrame()
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var rigid = new RigidBodySolver(model, take.MarkerNames);
        var skeleton = new SkeletonSolver(rigid);
        var thigh = model.IndexOfSegment("LThigh");
        var shank = model.IndexOfSegment("LShank");
        var frames = new Vec3[20][];
        for (var f = 0; f < 20; f++)
        {
            frames[f] = take.Frame(f).ToArray();
            if (f >= 10)
            {
                for (var i = 0; i < take.MarkerCount; i++)
                {
                    if (rigid.SegmentOfMarker[i] == thigh || rigid.SegmentOfMarker[i] == shank)
                    {
                        frames[f][i] = Vec3.Missing;
                    }
                }
            }
        }
        var predicted = take.Frame(15).ToArray();
        for (var f = 0; f < 20; f++)
        {
            rigid.Solve(frames[f], [], [], []);
            skeleton.Solve(predicted);
        }
        // The former 50 unmeasured repeats of frame 15 are now the probe's warm-ups (4 x 50).
        var allocated = AllocationProbe.Least(() =>
        {
            for (var r = 0; r < 50; r++)
            {
                rigid.Solve(frames[15], [], [], []);
                skeleton.Solve(predicted);
            }
        });
        Assert.Equal(0, allocated);
        Assert.True(skeleton.Placed[thigh] && skeleton.Placed[shank]);
    }
}
