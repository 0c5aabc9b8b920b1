using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>The rigid-body and bone tracks <see cref="TakeRepairer"/> records from the stages' poses.</summary>
public sealed class BodyTrackRecorderTests
{
    /// <summary>The calibrated figure's LFArm (segment 4) is fully hidden on these frames.</summary>
    private const int HiddenSegment = 4;
    private const int HiddenFrom = 400;
    private const int HiddenTo = 520;

    /// <summary>8 s of the calibrated figure (same marker templates as its model), 0.5 mm noise, 3% gaps, one segment hidden for 1 s.</summary>
    private static readonly Lazy<(Take Truth, Take Take, RepairResult Result)> WithModel = new(() =>
    {
        var figure = CalibratedFigure.Figure;
        var truth = figure.MakeTake(seconds: 8, rateHz: 120, noiseSdMetres: 0, gapFraction: 0, seed: 11);
        var take = figure.MakeTake(seconds: 8, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0.03, seed: 11);
        for (var m = 0; m < take.MarkerCount; m++)
        {
            if (figure.SegmentOfMarker[m] == HiddenSegment)
            {
                for (var f = HiddenFrom; f < HiddenTo; f++)
                {
                    take.Set(f, m, Vec3.Missing);
                }
            }
        }
        var result = TakeRepairer.Repair(take, RepairOptions.Default, null, RepairStages.ForTake(RepairMode.Realtime, CalibratedFigure.Model));
        return (truth, take, result);
    });

    /// <summary>The walk of the online-model tests: 9 s, three single-marker gaps late in the take.</summary>
    private static readonly Lazy<Take> Walk = new(() =>
    {
        var figure = new ArticulatedFigure(seed: 3);
        var take = figure.MakeTake(seconds: 9, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 4);
        foreach (var (marker, start) in new[] { (0, 700), (5, 760), (10, 820) })
        {
            for (var f = start; f < start + 120; f++)
            {
                take.Set(f, marker, Vec3.Missing);
            }
        }
        return take;
    });

    private static BodyModel Model => CalibratedFigure.Model;

    private static RigidBodyTrack Track(Take take, string name, RigidBodyKind kind)
    {
        var found = take.RigidBodies.Where(t => t.Name == name && t.Kind == kind).ToList();
        Assert.True(found.Count == 1, $"{found.Count} {kind} tracks named '{name}'");
        return found[0];
    }

    private static RigidTransform Pose(RigidBodyTrack track, int frame) => new(track.Rotations[frame], track.Positions[frame]);

    private static bool SameBits(double a, double b) => BitConverter.DoubleToInt64Bits(a) == BitConverter.DoubleToInt64Bits(b);

    private static bool SameBits(Vec3 a, Vec3 b) => SameBits(a.X, b.X) && SameBits(a.Y, b.Y) && SameBits(a.Z, b.Z);

    private static bool SameBits(Quat a, Quat b) => SameBits(a.X, b.X) && SameBits(a.Y, b.Y) && SameBits(a.Z, b.Z) && SameBits(a.W, b.W);

    /// <summary>The figure's segment index of a model segment (by its first marker).</summary>
    private static int FigureSegment(BodySegment segment, Take take) =>
        CalibratedFigure.Figure.SegmentOfMarker[take.IndexOf(segment.Markers[0].Name)];

    [Fact]
    public void Repair_WithAModel_RecordsARigidBodyAndABonePerSegment_TrackedOnMostFrames()
    {
        var (_, take, result) = WithModel.Value;
        var output = result.Output;
        Assert.Equal(2 * Model.Segments.Count, output.RigidBodies.Count);
        Assert.Equal(Model.Segments.Count, result.Segments.Count);
        Assert.Equal(1, result.ModelVersions);
        Assert.Equal(output.RigidBodies.Count, output.RigidBodies.Select(t => t.Id).Distinct().Count());
        Assert.Equal(output.RigidBodies.Count, output.RigidBodies.Select(t => t.Name).Distinct().Count());
        foreach (var segment in Model.Segments)
        {
            var summary = result.Segments.Single(s => s.Segment == segment.Name);
            Assert.Equal(segment.Name, summary.RigidBodyTrack);
            Assert.Equal("MarkerRepair:" + segment.Name, summary.BoneTrack);
            Assert.Equal(segment.Markers.Select(m => m.Name), summary.Markers);
            var rigid = Track(output, summary.RigidBodyTrack, RigidBodyKind.RigidBody);
            var bone = Track(output, summary.BoneTrack, RigidBodyKind.Bone);
            Assert.True(rigid.HasMeanError);
            var tracked = rigid.Positions.Count(p => p.IsValid);
            Assert.Equal(summary.FramesTracked, tracked);
            Assert.Equal(tracked, rigid.Rotations.Count(q => q.IsValid));
            Assert.Equal(tracked, rigid.MeanErrorMetres.Count(float.IsFinite));
            Assert.Equal(take.FrameCount, summary.FramesTracked + summary.FramesPlaced + summary.FramesMissing);
            Assert.Equal(summary.FramesTracked + summary.FramesPlaced, bone.Positions.Count(p => p.IsValid));
            var share = FigureSegment(segment, take) == HiddenSegment ? 0.8 : 0.95;
            Assert.True(tracked >= share * take.FrameCount, $"{segment.Name}: tracked on {tracked} of {take.FrameCount} frames");
            Assert.InRange(summary.MeanMarkerErrorMm, 0.05, 2.0);
            Assert.InRange(summary.P95MarkerErrorMm, summary.MeanMarkerErrorMm, 4.0);
        }
    }

    [Fact]
    public void RigidBodyPoses_AppliedToTheTemplates_ReproduceTheMeasuredMarkers()
    {
        var (truth, take, result) = WithModel.Value;
        foreach (var segment in Model.Segments)
        {
            var rigid = Track(result.Output, segment.Name, RigidBodyKind.RigidBody);
            double sumMeasured = 0, sumTruth = 0, sumRecorded = 0, sumOwnRms = 0;
            int nMeasured = 0, nTruth = 0, frames = 0;
            var worst = 0.0;
            for (var f = 0; f < take.FrameCount; f++)
            {
                if (!rigid.Positions[f].IsValid)
                {
                    continue;
                }
                var pose = Pose(rigid, f);
                double frameSum = 0;
                var frameCount = 0;
                foreach (var marker in segment.Markers)
                {
                    var m = take.IndexOf(marker.Name);
                    var predicted = pose.Apply(marker.LocalPositionMetres);
                    var d2 = (predicted - truth.Get(f, m)).LengthSquared;
                    sumTruth += d2;
                    nTruth++;
                    var measured = take.Get(f, m);
                    if (measured.IsValid)
                    {
                        var e2 = (predicted - measured).LengthSquared;
                        worst = Math.Max(worst, Math.Sqrt(e2));
                        sumMeasured += e2;
                        nMeasured++;
                        frameSum += e2;
                        frameCount++;
                    }
                }
                sumRecorded += rigid.MeanErrorMetres[f];
                sumOwnRms += Math.Sqrt(frameSum / Math.Max(1, frameCount));
                frames++;
            }
            var rmsMeasured = Math.Sqrt(sumMeasured / nMeasured);
            var rmsTruth = Math.Sqrt(sumTruth / nTruth);
            Assert.True(rmsMeasured < 0.002, $"{segment.Name}: template on pose vs measured markers RMS {rmsMeasured * 1000:F2} mm");
            // Against the truth, the markers the fit did not see too (a three-marker segment fitted from two and its prediction).
            Assert.True(rmsTruth < 0.006, $"{segment.Name}: template on pose vs true markers RMS {rmsTruth * 1000:F2} mm");
            Assert.True(worst < 0.008, $"{segment.Name}: worst marker {worst * 1000:F2} mm from its template");
            // The recorded mean marker error is the fit's RMS over the markers it used: about the one computed here.
            var recorded = sumRecorded / frames;
            var own = sumOwnRms / frames;
            Assert.True(Math.Abs(recorded - own) < 0.0005, $"{segment.Name}: recorded mean error {recorded * 1000:F2} mm, recomputed {own * 1000:F2} mm");
        }
    }

    [Fact]
    public void Bones_StartAtTheJointWithTheirParent_AndNameTheParentsBone()
    {
        var (_, take, result) = WithModel.Value;
        var figure = CalibratedFigure.Figure;
        var poses = new RigidTransform[figure.SegmentCount];
        foreach (var segment in Model.Segments)
        {
            var bone = Track(result.Output, "MarkerRepair:" + segment.Name, RigidBodyKind.Bone);
            var parent = Model.ParentOf(segment.Name);
            Assert.Equal(parent is null ? null : "MarkerRepair:" + parent, bone.Parent);
            var s = FigureSegment(segment, take);
            if (ArticulatedFigure.Parent(s) < 0)
            {
                continue;
            }
            // The figure's segment frames have their origin at the joint with the parent.
            double sum = 0;
            var count = 0;
            for (var f = 0; f < take.FrameCount; f += 4)
            {
                if (!bone.Positions[f].IsValid)
                {
                    continue;
                }
                figure.Poses(f / take.FrameRateHz, poses);
                sum += (bone.Positions[f] - poses[s].Translation).LengthSquared;
                count++;
            }
            var rms = Math.Sqrt(sum / count);
            Assert.True(rms < 0.02, $"{segment.Name}: bone origin {rms * 1000:F1} mm RMS from the true joint");
        }
    }

    [Fact]
    public void HiddenSegment_GetsAPlacedBonePose_AndNoRigidBodyPose()
    {
        var (truth, take, result) = WithModel.Value;
        var segment = Model.Segments.Single(s => FigureSegment(s, take) == HiddenSegment);
        var rigid = Track(result.Output, segment.Name, RigidBodyKind.RigidBody);
        var bone = Track(result.Output, "MarkerRepair:" + segment.Name, RigidBodyKind.Bone);
        var summary = result.Segments.Single(s => s.Segment == segment.Name);
        Assert.True(summary.FramesPlaced >= HiddenTo - HiddenFrom - 2, $"placed on {summary.FramesPlaced} frames");
        var origin = Model.Joints.Single(j => j.Child == segment.Name).CentreInChildMetres;
        double sum = 0;
        var count = 0;
        for (var f = HiddenFrom; f < HiddenTo; f++)
        {
            Assert.False(rigid.Positions[f].IsValid, $"frame {f}: rigid pose of a hidden segment");
            Assert.False(rigid.Rotations[f].IsValid);
            Assert.True(float.IsNaN(rigid.MeanErrorMetres[f]));
            Assert.True(bone.Positions[f].IsValid && bone.Rotations[f].IsValid, $"frame {f}: no bone pose");
            // The bone's pose is the segment's, its origin moved to the joint: undo that and place the markers.
            var segmentPose = new RigidTransform(bone.Rotations[f], bone.Positions[f] - bone.Rotations[f].Rotate(origin));
            foreach (var marker in segment.Markers)
            {
                var m = take.IndexOf(marker.Name);
                sum += (segmentPose.Apply(marker.LocalPositionMetres) - truth.Get(f, m)).LengthSquared;
                count++;
            }
        }
        var rms = Math.Sqrt(sum / count);
        // The bone is what the skeleton placed: its template agrees with the repaired markers (which fuse it with
        // the filter's prediction), and it is no further from the truth than they are.
        double sumOutput = 0, sumOutputTruth = 0;
        var skeleton = 0;
        for (var f = HiddenFrom; f < HiddenTo; f++)
        {
            var segmentPose = new RigidTransform(bone.Rotations[f], bone.Positions[f] - bone.Rotations[f].Rotate(origin));
            foreach (var marker in segment.Markers)
            {
                var m = take.IndexOf(marker.Name);
                skeleton += result.Output.Provenance![f * take.MarkerCount + m] == SampleProvenance.Skeleton ? 1 : 0;
                sumOutput += (segmentPose.Apply(marker.LocalPositionMetres) - result.Output.Get(f, m)).LengthSquared;
                sumOutputTruth += (result.Output.Get(f, m) - truth.Get(f, m)).LengthSquared;
            }
        }
        var toOutput = Math.Sqrt(sumOutput / count);
        var outputToTruth = Math.Sqrt(sumOutputTruth / count);
        Assert.True(skeleton > count / 2, $"{skeleton} of {count} hidden samples from the skeleton");
        Assert.True(toOutput < 0.015, $"placed bone's markers {toOutput * 1000:F1} mm RMS from the repaired markers");
        Assert.True(rms < outputToTruth + 0.01 && rms < 0.2, $"placed bone's markers {rms * 1000:F1} mm RMS from the truth (repaired markers {outputToTruth * 1000:F1} mm)");
    }

    [Fact]
    public void Orientations_KeepAContinuousSign()
    {
        var output = WithModel.Value.Result.Output;
        foreach (var track in output.RigidBodies)
        {
            var last = Quat.Missing;
            for (var f = 0; f < output.FrameCount; f++)
            {
                var q = track.Rotations[f];
                if (!q.IsValid)
                {
                    continue;
                }
                Assert.InRange(q.X * q.X + q.Y * q.Y + q.Z * q.Z + q.W * q.W, 1 - 1e-9, 1 + 1e-9);
                if (last.IsValid)
                {
                    Assert.True(q.X * last.X + q.Y * last.Y + q.Z * last.Z + q.W * last.W >= 0, $"{track.Name} frame {f}: sign flip");
                }
                last = q;
            }
        }
    }

    [Fact]
    public void Continuous_FlipsAQuaternionOppositeTheLastOne_AndKeepsTheRotation()
    {
        var last = Quat.Missing;
        var a = Quat.FromAxisAngle(new Vec3(0, 1, 0), 0.3);
        Assert.Equal(a, BodySegmentRecord.Continuous(a, ref last));
        var b = Quat.FromAxisAngle(new Vec3(0, 1, 0), 0.35);
        var negated = new Quat(-b.X, -b.Y, -b.Z, -b.W);
        var kept = BodySegmentRecord.Continuous(negated, ref last);
        Assert.Equal(b, kept);
        Assert.Equal(b, last);
        var v = new Vec3(0.3, -0.2, 0.9);
        Assert.True((negated.Rotate(v) - kept.Rotate(v)).Length < 1e-12);
        var c = Quat.FromAxisAngle(new Vec3(1, 0, 0), 0.1);
        Assert.Equal(c.W > 0 ? c : new Quat(-c.X, -c.Y, -c.Z, -c.W), BodySegmentRecord.Continuous(c, ref last));
    }

    [Fact]
    public void Continuous_KeepsTheSignOfTheLastOne_NotAPositiveW()
    {
        // Past a half turn W is negative: a continuous track keeps it so, where forcing W >= 0 would flip it.
        var axis = new Vec3(0, 1, 0);
        var last = Quat.FromAxisAngle(axis, 3.0);
        var q = Quat.FromAxisAngle(axis, 3.3);
        Assert.True(q.W < 0);
        Assert.Equal(q, BodySegmentRecord.Continuous(q, ref last));
        Assert.Equal(q, last);
    }

    [Fact]
    public void RecordBodiesOff_AddsNoTracks_AndTheInputsOwnTracksStayAsTheyAre()
    {
        var figure = CalibratedFigure.Figure;
        var take = figure.MakeTake(seconds: 2, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 5);
        var segment = Model.Segments[0].Name;
        var own = new RigidBodyTrack(segment, "1", RigidBodyKind.RigidBody, take.FrameCount) { HasMeanError = true };
        own.Positions[3] = new Vec3(1, 2, 3);
        own.Rotations[3] = new Quat(0, 0, 0, 1);
        var ownBone = new RigidBodyTrack("MarkerRepair:" + segment, "7", RigidBodyKind.Bone, take.FrameCount) { Parent = "Somewhere" };
        take.RigidBodies.Add(own);
        take.RigidBodies.Add(ownBone);
        var stages = RepairStages.ForTake(RepairMode.Realtime, Model);

        var off = TakeRepairer.Repair(take, RepairOptions.Default with { RecordBodies = false }, null, stages);
        Assert.Equal(2, off.Output.RigidBodies.Count);
        Assert.Empty(off.Segments);
        Assert.Equal(0, off.ModelVersions);

        var on = TakeRepairer.Repair(take, RepairOptions.Default, null, stages);
        var tracks = on.Output.RigidBodies;
        Assert.Equal(2 + 2 * Model.Segments.Count, tracks.Count);
        Assert.Equal(segment, tracks[0].Name);
        Assert.Equal(new Vec3(1, 2, 3), tracks[0].Positions[3]);
        Assert.False(tracks[0].Positions[4].IsValid);
        Assert.Equal("Somewhere", tracks[1].Parent);
        // Ours step aside: a suffix on the names taken, Ids after the input's.
        var summary = on.Segments.Single(s => s.Segment == segment);
        Assert.Equal(segment + " (MarkerRepair 2)", summary.RigidBodyTrack);
        Assert.Equal("MarkerRepair:" + segment + " (MarkerRepair 2)", summary.BoneTrack);
        Assert.Equal(tracks.Count, tracks.Select(t => t.Name).Distinct().Count());
        Assert.Equal(tracks.Count, tracks.Select(t => t.Id).Distinct().Count());
        Assert.All(tracks.Skip(2), t => Assert.True(int.Parse(t.Id, System.Globalization.CultureInfo.InvariantCulture) > 7));
        // The filter alone has no poses to record.
        Assert.Equal(2, TakeRepairer.Repair(take, RepairOptions.Default).Output.RigidBodies.Count);
    }

    [Fact]
    public void Realtime_WithTheModelLearnedOnline_TracksAreCausal_TruncatedTakesGiveTheSamePrefix()
    {
        var take = Walk.Value;
        var full = RepairOnline(take);
        Assert.True(full.ModelVersions >= 3, $"{full.ModelVersions} model versions");
        Assert.NotEmpty(full.Output.RigidBodies);
        // Before the first model (2 s) nothing is recorded.
        Assert.All(full.Output.RigidBodies, t => Assert.DoesNotContain(t.Positions.Take(239), p => p.IsValid));
        foreach (var k in new[] { 241, 481, 1000 })
        {
            var prefix = RepairOnline(Truncate(take, k));
            var tracks = prefix.Output.RigidBodies;
            Assert.NotEmpty(tracks);
            foreach (var t in tracks)
            {
                var match = full.Output.RigidBodies.Single(u => u.Name == t.Name && u.Kind == t.Kind);
                Assert.Equal(match.Id, t.Id);
                for (var f = 0; f < k; f++)
                {
                    Assert.True(SameBits(match.Positions[f], t.Positions[f]), $"k={k}: {t.Name} position of frame {f} differs");
                    Assert.True(SameBits(match.Rotations[f], t.Rotations[f]), $"k={k}: {t.Name} rotation of frame {f} differs");
                    Assert.True(SameBits(match.MeanErrorMetres[f], t.MeanErrorMetres[f]), $"k={k}: {t.Name} mean error of frame {f} differs");
                }
            }
            // A track the prefix does not have is one of a segment first seen after it.
            foreach (var u in full.Output.RigidBodies)
            {
                if (!tracks.Any(t => t.Name == u.Name && t.Kind == u.Kind))
                {
                    Assert.DoesNotContain(u.Positions.Take(k), p => p.IsValid);
                }
            }
        }
    }

    [Theory]
    [InlineData(RepairMode.Realtime)]
    [InlineData(RepairMode.Offline)]
    public void Repair_ConsumingTheInput_GivesTheSameOutputAsACopy(RepairMode mode)
    {
        // The walk with spikes, residuals and a track of its own, so that every part of the output is compared.
        Take Input()
        {
            var take = Walk.Value.Clone();
            var residuals = take.EnsureResiduals();
            for (var i = 0; i < residuals.Length; i++)
            {
                residuals[i] = take.Positions[i].IsValid ? 0.0002f + 0.0001f * (i % 7) : float.NaN;
            }
            foreach (var (marker, frame) in new[] { (3, 400), (12, 650), (20, 900) })
            {
                take.Set(frame, marker, take.Get(frame, marker) + new Vec3(0.08, 0, 0));
            }
            var own = new RigidBodyTrack("Prop", "1", RigidBodyKind.RigidBody, take.FrameCount);
            own.Positions[5] = new Vec3(1, 2, 3);
            take.RigidBodies.Add(own);
            return take;
        }
        var options = RepairOptions.Default with { Mode = mode };
        var copy = TakeRepairer.Repair(Input(), options, null, RepairStages.ForTake(mode, null));
        var input = Input();
        var consumed = TakeRepairer.Repair(input, options, null, RepairStages.ForTake(mode, null), consumeInput: true);
        // Realtime repairs in place; offline needs the whole input and copies it anyway.
        Assert.Equal(mode == RepairMode.Realtime, ReferenceEquals(input, consumed.Output));
        Assert.NotEqual(0, copy.Totals.Corrected);
        Assert.Equal(copy.Totals, consumed.Totals);
        Assert.Equal(copy.Counts, consumed.Counts);
        Assert.Equal(copy.Events, consumed.Events);
        var a = copy.Output;
        var b = consumed.Output;
        for (var i = 0; i < a.Positions.Length; i++)
        {
            Assert.True(SameBits(a.Positions[i], b.Positions[i]), $"sample {i}: position differs");
            Assert.Equal(a.Provenance![i], b.Provenance![i]);
            Assert.True(SameBits(a.Residuals![i], b.Residuals![i]), $"sample {i}: residual differs");
        }
        Assert.Equal(a.RigidBodies.Select(t => t.Name), b.RigidBodies.Select(t => t.Name));
        Assert.True(a.RigidBodies.Count > 2, $"{a.RigidBodies.Count} tracks");
        for (var t = 0; t < a.RigidBodies.Count; t++)
        {
            for (var f = 0; f < a.FrameCount; f++)
            {
                Assert.True(SameBits(a.RigidBodies[t].Positions[f], b.RigidBodies[t].Positions[f]), $"{a.RigidBodies[t].Name} frame {f}: position differs");
                Assert.True(SameBits(a.RigidBodies[t].Rotations[f], b.RigidBodies[t].Rotations[f]), $"{a.RigidBodies[t].Name} frame {f}: rotation differs");
                Assert.True(SameBits(a.RigidBodies[t].MeanErrorMetres[f], b.RigidBodies[t].MeanErrorMetres[f]), $"{a.RigidBodies[t].Name} frame {f}: mean error differs");
            }
        }
        Assert.NotNull(copy.Segments);
        Assert.Equal(copy.Segments.Select(x => x with { Markers = [] }), consumed.Segments!.Select(x => x with { Markers = [] }));
        Assert.Equal(copy.Segments.Select(x => string.Join(",", x.Markers)), consumed.Segments!.Select(x => string.Join(",", x.Markers)));
    }

    [Fact]
    public void Select_GivesTheOrderStatisticOfASortedCopy()
    {
        var rng = new Random(5);
        foreach (var n in new[] { 1, 2, 3, 10, 101, 4096 })
        {
            foreach (var distinct in new[] { 2, 50, 1_000_000 })
            {
                var values = new double[n];
                for (var i = 0; i < n; i++)
                {
                    values[i] = rng.Next(distinct) * 0.25;
                }
                var sorted = values.Order().ToArray();
                foreach (var k in new[] { 0, n / 2, (int)Math.Ceiling(0.95 * n) - 1, n - 1 })
                {
                    Assert.Equal(sorted[k], BodyTrackRecorder.Select(values.ToArray(), k));
                }
            }
        }
    }

    [Fact]
    public void Offline_RecordsTheTracksOfTheForwardPass()
    {
        var figure = CalibratedFigure.Figure;
        var take = figure.MakeTake(seconds: 3, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0.03, seed: 6);
        var options = RepairOptions.Default with { Mode = RepairMode.Offline };
        var result = TakeRepairer.Repair(take, options, null, RepairStages.ForTake(RepairMode.Offline, Model));
        Assert.Equal(Model.Segments.Count, result.Segments.Count);
        Assert.Equal(2 * Model.Segments.Count, result.Output.RigidBodies.Count);
        Assert.All(result.Segments, s => Assert.True(s.FramesTracked > 0.9 * take.FrameCount, $"{s.Segment}: {s.FramesTracked}"));
    }

    [Fact]
    public void Record_InSteadyState_AllocatesNothing()
    {
        var take = CalibratedFigure.Figure.MakeTake(seconds: 1, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 8);
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default, RepairStages.ForLayout(take.MarkerNames, take.FrameRateHz, Model));
        // Recording a frame twice into one recorder would count it twice, so each frame's Record is measured
        // once into each of three recorders fed the same frames; the least of the three counts per frame.
        var recorders = new BodyTrackRecorder[3];
        for (var i = 0; i < recorders.Length; i++)
        {
            recorders[i] = new BodyTrackRecorder(take.FrameCount, []);
        }
        var frame = session.CreateFrame(0);
        IBodyPoseSource poses = session.BodyPoses!;
        var at = 0;
        var next = 0;
        var record = () => recorders[next++].Record(poses, at);
        long allocated = 0;
        for (var f = 0; f < take.FrameCount; f++)
        {
            frame.FrameNumber = f;
            for (var m = 0; m < take.MarkerCount; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            session.Process(frame);
            poses = session.BodyPoses!;
            at = f;
            next = 0;
            if (f == 0)
            {
                // The first frame binds the model (allocates the tracks): not measured, as before.
                for (var i = 0; i < recorders.Length; i++)
                {
                    record();
                }
            }
            else
            {
                allocated += AllocationProbe.Least(record, warmUps: 0, runs: recorders.Length);
            }
            Assert.Equal(recorders.Length, next);
        }
        Assert.Equal(0, allocated);
        foreach (var recorder in recorders)
        {
            Assert.Equal(Model.Segments.Count, recorder.Records.Count);
            Assert.All(recorder.Records, r => Assert.True(r.FramesTracked > 100));
        }
    }

    [Fact]
    public async Task Record_HalfABlockBeforeTheNextBlock_HasItsStorageMadeAhead()
    {
        const int block = FrameSeries<Vec3>.BlockFrames;
        var take = CalibratedFigure.Figure.MakeTake(seconds: (block + 10) / 120.0, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 9);
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default, RepairStages.ForLayout(take.MarkerNames, take.FrameRateHz, Model));
        var recorder = new BodyTrackRecorder(take.FrameCount, []);
        var frame = session.CreateFrame(0);
        for (var f = 0; f < block; f++)
        {
            frame.FrameNumber = f;
            for (var m = 0; m < take.MarkerCount; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            session.Process(frame);
            recorder.Record(session.BodyPoses!, f);
            if (f == block / 2 - 1)
            {
                Assert.Null(recorder.Preparing);
            }
        }
        Assert.NotNull(recorder.Preparing);
        await recorder.Preparing!;
        // Frame block (the second block's first) is not recorded yet, and its storage is there for every segment.
        Assert.All(recorder.Records, r =>
        {
            Assert.Equal(2, r.Rigid.Positions.AllocatedBlocks);
            Assert.Equal(2, r.Bone.Rotations.AllocatedBlocks);
            Assert.False(r.Rigid.Positions[block].IsValid);
        });
        var summaries = recorder.Finish(take.Clone());
        Assert.All(summaries, s => Assert.Equal(block, s.FramesTracked + s.FramesPlaced));
    }

    [Fact]
    public void ErrorStatistics_GiveTheMeanAndTheNearestRank95thPercentileInMillimetres()
    {
        var errors = new float[40];
        Array.Fill(errors, float.NaN);
        for (var i = 0; i < 20; i++)
        {
            errors[2 * i] = (i + 1) * 0.001f; // 1 .. 20 mm
        }
        var (mean, p95) = BodyTrackRecorder.ErrorStatisticsMm(errors);
        Assert.Equal(10.5, mean, 4);
        Assert.Equal(19.0, p95, 4); // ceil(0.95 * 20) = 19th of 20
        var (none, nonep95) = BodyTrackRecorder.ErrorStatisticsMm([float.NaN]);
        Assert.True(double.IsNaN(none) && double.IsNaN(nonep95));
    }

    private static RepairResult RepairOnline(Take take) =>
        TakeRepairer.Repair(take, RepairOptions.Default, null, RepairStages.ForTake(RepairMode.Realtime, null));

    private static Take Truncate(Take take, int frames)
    {
        var t = new Take(take.FrameRateHz, take.FirstFrame, take.MarkerNames, frames);
        Array.Copy(take.Positions, t.Positions, frames * take.MarkerCount);
        return t;
    }
}
