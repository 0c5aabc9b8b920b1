using System.Numerics;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Repair;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Repair;

public sealed class BodyRebroadcastTests
{
    private const int Ours = NatNetBodyOptions.FirstAssetId;

    private static NatNetRepairProcessor Processor(NatNetBodyOptions? bodies = null) =>
        new(RepairOptions.Default, null, BodyFrames.RateHz, NatNetRepairProcessor.DefaultSpareSlots, bodies ?? NatNetBodyOptions.Default);

    private static double Mm(Vec3 a, Vec3 b) => (a - b).Length * 1000;

    [Fact]
    public void DefinitionsWithMarkerOffsets_GiveTheModel_AndAHiddenMarkerIsFilledFromThatRigidBody()
    {
        var defs = BodyFrames.WandDefinitions();
        var logged = new List<string>();
        var p = Processor(new NatNetBodyOptions { Log = (_, m) => logged.Add(m) });
        var filterOnly = new NatNetRepairProcessor(RepairOptions.Default, null, BodyFrames.RateHz);
        var frame = new FrameOfData();
        var other = new FrameOfData();
        for (var f = 1; f <= 60; f++)
        {
            p.Process(BodyFrames.FillWand(frame, f), defs);
            filterOnly.Process(BodyFrames.FillWand(other, f), defs);
        }
        Assert.Equal(NatNetModelSource.Definitions, p.ModelSource);
        Assert.Contains("Wand 4 markers", p.ModelSummary, StringComparison.Ordinal);
        Assert.Contains(logged, m => m.Contains("upstream's definitions", StringComparison.Ordinal));
        var model = p.Session!.BodyPoses!.Model!;
        Assert.Equal("Wand", Assert.Single(model.Segments).Name);
        Assert.Equal(["Wand:Marker1", "Wand:Marker2", "Wand:Marker3", "Wand:Marker4"], model.Segments[0].Markers.Select(m => m.Name));

        var worstRigid = 0.0;
        var worstFilter = 0.0;
        var fromRigid = 0;
        for (var f = 61; f <= 120; f++)
        {
            p.Process(BodyFrames.FillWand(frame, f, 1), defs);
            filterOnly.Process(BodyFrames.FillWand(other, f, 1), defs);
            var truth = BodyFrames.WandMarker(1, f);
            var filled = BodyFrames.Find(frame, BodyFrames.WandMarkerId(1));
            Assert.True(filled.HasValue, $"frame {f}: hidden marker not filled");
            Assert.True((filled.Value.Params & LabeledMarkerParams.ModelSolved) != 0);
            if (ProvenanceOf(p, BodyFrames.WandMarkerId(1)) == SampleProvenance.RigidBody)
            {
                fromRigid++;
            }
            worstRigid = Math.Max(worstRigid, Mm(BodyFrames.ToVec3(filled.Value.Position), truth));
            worstFilter = Math.Max(worstFilter, Mm(BodyFrames.ToVec3(BodyFrames.Find(other, BodyFrames.WandMarkerId(1))!.Value.Position), truth));
        }
        // Half a second of tumbling at 3 rad/s: the rigid body puts the marker where it is; the filter alone drifts away.
        Assert.True(worstRigid < 0.5, $"filled from the rigid body: worst {worstRigid:0.000} mm");
        // The fusion may keep the filter's prediction for the first frame or two of the gap (it is as good then).
        Assert.True(fromRigid >= 55, $"only {fromRigid} of 60 gap frames filled from the rigid body");
        Assert.True(worstFilter > 20, $"the filter alone should be far off here (worst {worstFilter:0.0} mm), or the test proves nothing");
    }

    private static SampleProvenance ProvenanceOf(NatNetRepairProcessor p, int id)
    {
        Assert.True(p.Layout.TryGetSlot(id, out var slot));
        return p.LastProvenance(slot);
    }

    [Fact]
    public void OurSegments_AreAddedAsRigidBodies_AfterMotivesUntouched_WithPosesThatReproduceTheMarkers()
    {
        var defs = BodyFrames.WandDefinitions();
        var p = Processor();
        var frame = new FrameOfData();
        for (var f = 1; f <= 100; f++)
        {
            BodyFrames.FillWand(frame, f);
            var motive = frame.RigidBodies[0];
            p.Process(frame, defs);
            Assert.Equal(2, frame.RigidBodies.Count);
            Assert.Equal(motive, frame.RigidBodies[0]);
            var ours = frame.RigidBodies[1];
            Assert.Equal(Ours, ours.Id);
            Assert.True(ours.TrackingValid);
            Assert.InRange(ours.MeanError, 0f, 0.0002f);
            var pose = BodyFrames.ToTransform(ours);
            for (var k = 0; k < BodyFrames.WandMarkers; k++)
            {
                var error = Mm(pose.Apply(BodyFrames.ToVec3(BodyFrames.WandOffsets[k])), BodyFrames.WandMarker(k, f));
                Assert.True(error < 0.05, $"frame {f} marker {k}: our rigid body puts it {error:0.000} mm off");
            }
            // The segment frame is Motive's pivot frame: the same pose as Motive's own rigid body.
            Assert.True((ours.Position - motive.Position).Length() < 1e-5f);
            Assert.True(Math.Abs(Quaternion.Dot(ours.Orientation, motive.Orientation)) > 0.999999f);
            // No joints: no skeleton.
            Assert.Equal(0, frame.Skeletons.Count);
            // 2.x layout: the body carries its markers with their ids and sizes.
            var legacy = frame.GetLegacyMarkers(ours);
            Assert.Equal(BodyFrames.WandMarkers, legacy.Length);
            Assert.Equal(BodyFrames.WandMarkerId(2), legacy[2].Id);
            Assert.Equal(0.014f, legacy[2].Size);
        }

        // Every marker hidden: the rigid body is still sent, not tracking valid.
        for (var f = 101; f <= 105; f++)
        {
            p.Process(BodyFrames.FillWand(frame, f, 0, 1, 2, 3), defs);
            var ours = BodyFrames.FindBody(frame, Ours)!.Value;
            Assert.False(ours.TrackingValid);
            Assert.Equal(0f, ours.MeanError);
        }
    }

    [Fact]
    public void NoBodies_LeavesTheRigidBodySectionAlone_ButStillUsesTheDefinitionsModel()
    {
        var defs = BodyFrames.WandDefinitions();
        var p = Processor(new NatNetBodyOptions { Rebroadcast = false });
        var frame = new FrameOfData();
        for (var f = 1; f <= 30; f++)
        {
            p.Process(BodyFrames.FillWand(frame, f, f > 20 ? [1] : []), defs);
            Assert.Equal(1, frame.RigidBodies.Count);
            Assert.Equal(FrameParams.None, frame.Params);
        }
        Assert.Equal(NatNetModelSource.Definitions, p.ModelSource);
        Assert.Null(p.ServedDefinitions);
        Assert.True(Mm(BodyFrames.ToVec3(BodyFrames.Find(frame, BodyFrames.WandMarkerId(1))!.Value.Position), BodyFrames.WandMarker(1, 30)) < 0.5);
    }

    [Fact]
    public void ModelPolicy_GivenModelWins_ElseDefinitions_ElseOnline()
    {
        var frame = new FrameOfData();
        var given = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        given.Process(BodyFrames.FillWand(frame, 1), BodyFrames.WandDefinitions());
        Assert.Equal(NatNetModelSource.Given, given.ModelSource);

        var online = Processor();
        online.Process(BodyFrames.FillArm(frame, 1), BodyFrames.ArmDefinitions());
        Assert.Equal(NatNetModelSource.Online, online.ModelSource);
        Assert.Contains("no rigid body with 3 or more markers", online.ModelSummary, StringComparison.Ordinal);

        var filter = Processor(new NatNetBodyOptions { LearnOnline = false });
        filter.Process(BodyFrames.FillArm(frame, 1), BodyFrames.ArmDefinitions());
        Assert.Equal(NatNetModelSource.None, filter.ModelSource);
        Assert.Null(filter.Session!.BodyPoses);

        // A rigid body of two markers is not enough.
        var two = new ModelDefinitionsMessage([new RigidBodyDescription("Pair", 3, -1, Vector3.Zero,
            [new RigidBodyMarkerDescription(Vector3.UnitX, 0, "A"), new RigidBodyMarkerDescription(Vector3.UnitY, 0, "B")])]);
        var pair = Processor();
        pair.Process(BodyFrames.FillWand(frame, 1), two);
        Assert.Equal(NatNetModelSource.Online, pair.ModelSource);
    }

    [Fact]
    public void GivenModelWithAJoint_RebroadcastsRigidBodiesAndASkeleton_BoneIdsSkeletonShiftedBy16_GlobalBonesAtTheJoints()
    {
        var defs = BodyFrames.ArmDefinitions();
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel(), SkeletonCoordinates = NatNetSkeletonCoordinates.Global });
        var frame = new FrameOfData();
        for (var f = 1; f <= 80; f++)
        {
            p.Process(BodyFrames.FillArm(frame, f), defs);
            // Skeleton id first in our range, then a rigid body per segment.
            Assert.Equal([Ours + 1, Ours + 2], frame.RigidBodies.AsSpan().ToArray().Select(b => b.Id));
            var skeleton = Assert.Single(frame.Skeletons.AsSpan().ToArray());
            Assert.Equal(Ours, skeleton.Id);
            var bones = frame.GetSkeletonBones(0);
            Assert.Equal(2, bones.Length);
            Assert.Equal((Ours << 16) | 1, bones[0].Id);
            Assert.Equal((Ours << 16) | 2, bones[1].Id);
            Assert.True(bones[0].TrackingValid && bones[1].TrackingValid);
            // Root bone: Upper's frame; Fore's bone origin at the elbow, oriented as Fore.
            Assert.True(Mm(BodyFrames.ToVec3(bones[0].Position), BodyFrames.UpperPose(f).Translation) < 0.05);
            var elbow = BodyFrames.UpperPose(f).Apply(BodyFrames.ElbowInUpper);
            Assert.True(Mm(BodyFrames.ToVec3(bones[1].Position), elbow) < 0.05, $"frame {f}: fore bone {Mm(BodyFrames.ToVec3(bones[1].Position), elbow):0.000} mm from the elbow");
            Assert.True(Math.Abs(Quaternion.Dot(bones[1].Orientation, BodyFrames.ToQuaternion(BodyFrames.ForePose(f).Rotation))) > 0.99999f);
            Assert.True(Mm(BodyFrames.ToTransform(frame.RigidBodies[1]).Translation, BodyFrames.ForePose(f).Translation) < 0.05);
        }
    }

    [Fact]
    public void LocalSkeletonCoordinates_ChildBoneIsTheOffsetFromItsParent_AndAHiddenSegmentIsPlacedByTheSkeleton()
    {
        var defs = BodyFrames.ArmDefinitions();
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        var frame = new FrameOfData();
        for (var f = 1; f <= 80; f++)
        {
            p.Process(BodyFrames.FillArm(frame, f), defs);
        }
        var bones = frame.GetSkeletonBones(0);
        Assert.True(Mm(BodyFrames.ToVec3(bones[1].Position), BodyFrames.ElbowInUpper) < 0.05, $"local fore bone at {bones[1].Position}");
        var relative = BodyFrames.UpperPose(80).Rotation.Conjugate() * BodyFrames.ForePose(80).Rotation;
        Assert.True(Math.Abs(Quaternion.Dot(bones[1].Orientation, BodyFrames.ToQuaternion(relative))) > 0.99999f);
        var sk = Assert.IsType<SkeletonDescription>(p.ServedDefinitions!.Descriptions[^1]);
        Assert.Equal(BodyFrames.ToVector3(BodyFrames.ElbowInUpper), sk.Bones[1].Offset);
        Assert.Equal(1, sk.Bones[1].ParentId);
        Assert.Equal(0, sk.Bones[0].ParentId);

        // Fore's markers all hidden: its rigid body is not tracking valid, its bone is (placed by the skeleton).
        for (var f = 81; f <= 84; f++)
        {
            p.Process(BodyFrames.FillArm(frame, f, 4, 5, 6, 7), defs);
            var fore = BodyFrames.FindBody(frame, Ours + 2)!.Value;
            Assert.False(fore.TrackingValid);
            var b = frame.GetSkeletonBones(0)[1];
            Assert.True(b.TrackingValid, $"frame {f}: the placed bone should be valid");
            Assert.True(p.Session!.BodyPoses!.Placed[1]);
            Assert.True(Mm(BodyFrames.ToVec3(b.Position), BodyFrames.ElbowInUpper) < 1, $"frame {f}: placed bone {Mm(BodyFrames.ToVec3(b.Position), BodyFrames.ElbowInUpper):0.00} mm off the elbow offset");
        }
    }

    [Theory]
    [InlineData("2.9")]
    [InlineData("3.1")]
    [InlineData("4.1")]
    public void FrameWithOurBodiesAndSkeleton_RoundTripsThroughTheCodec(string version)
    {
        var v = NatNetVersion.Parse(version);
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        var frame = new FrameOfData();
        for (var f = 1; f <= 40; f++)
        {
            p.Process(BodyFrames.FillArm(frame, f, f > 35 ? [2] : []), BodyFrames.ArmDefinitions());
        }
        Assert.Equal(2, frame.RigidBodies.Count);
        Assert.Equal(1, frame.Skeletons.Count);
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var w = frame.TryWrite(buffer, v);
        Assert.True(w.IsSuccess, w.ToString());
        var r = NatNetPacket.TryRead(buffer.AsSpan(0, w.BytesWritten), out var packet);
        Assert.True(r.IsSuccess);
        var decoded = new FrameOfData();
        r = FrameOfData.TryRead(packet.Payload, v, decoded, out var consumed);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(packet.Payload.Length, consumed);

        Assert.Equal(frame.RigidBodies.Count, decoded.RigidBodies.Count);
        for (var i = 0; i < frame.RigidBodies.Count; i++)
        {
            var e = frame.RigidBodies[i];
            var a = decoded.RigidBodies[i];
            Assert.Equal((e.Id, e.Position, e.Orientation, e.MeanError, e.Params), (a.Id, a.Position, a.Orientation, a.MeanError, a.Params));
            if (v.Major < 3)
            {
                Assert.Equal(frame.GetLegacyMarkers(e).ToArray(), decoded.GetLegacyMarkers(a).ToArray());
                Assert.Equal(4, a.LegacyMarkerCount); // U3 hidden upstream but filled from the rigid body: carried too
            }
            else
            {
                Assert.Equal(0, a.LegacyMarkerCount);
            }
        }
        Assert.Equal(frame.Skeletons[0], decoded.Skeletons[0]);
        Assert.Equal(frame.GetSkeletonBones(0).ToArray().Select(b => (b.Id, b.Position, b.Orientation, b.Params)),
            decoded.GetSkeletonBones(0).ToArray().Select(b => (b.Id, b.Position, b.Orientation, b.Params)));
        Assert.Equal(frame.LabeledMarkers.Count, decoded.LabeledMarkers.Count);
    }

    [Theory]
    [InlineData("2.9")]
    [InlineData("3.1")]
    [InlineData("4.1")]
    public void ServedDefinitions_AreTheUpstreamsFollowedByOurAssets_AndDecodeBack(string version)
    {
        var v = NatNetVersion.Parse(version);
        var upstream = new ModelDefinitionsMessage([.. BodyFrames.ArmDefinitions().Descriptions, .. BodyFrames.WandDefinitions().Descriptions.Take(1)]);
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        var frame = new FrameOfData();
        p.Process(BodyFrames.FillArm(frame, 1), upstream);
        var served = p.ServedDefinitions!;
        Assert.Equal(upstream.Descriptions.Count + 3, served.Descriptions.Count);
        for (var i = 0; i < upstream.Descriptions.Count; i++)
        {
            Assert.Same(upstream.Descriptions[i], served.Descriptions[i]);
        }

        var decoded = Decode(served, v);
        Assert.Equal(served.Descriptions.Count, decoded.Descriptions.Count);
        var upper = Assert.IsType<RigidBodyDescription>(decoded.Descriptions[^3]);
        var fore = Assert.IsType<RigidBodyDescription>(decoded.Descriptions[^2]);
        var skeleton = Assert.IsType<SkeletonDescription>(decoded.Descriptions[^1]);
        Assert.Equal(("MarkerRepair_Upper", Ours + 1, -1), (upper.Name, upper.Id, upper.ParentId));
        Assert.Equal(("MarkerRepair_Fore", Ours + 2), (fore.Name, fore.Id));
        Assert.Equal(("MarkerRepair", Ours), (skeleton.Name, skeleton.Id));
        Assert.Equal(["Upper", "Fore"], skeleton.Bones.Select(b => b.Name));
        Assert.Equal([1, 2], skeleton.Bones.Select(b => b.Id));
        Assert.Equal([0, 1], skeleton.Bones.Select(b => b.ParentId));
        if (v.IsAtLeast(3, 0))
        {
            Assert.Equal(BodyFrames.ForeTemplates.Select(BodyFrames.ToVector3), fore.Markers.Select(m => m.Offset));
        }
        else
        {
            Assert.Empty(fore.Markers);
        }
        if (v.IsAtLeast(4, 0))
        {
            Assert.Equal(["Arm:F1", "Arm:F2", "Arm:F3", "Arm:F4"], fore.Markers.Select(m => m.Name));
        }
        else if (v.IsAtLeast(3, 0))
        {
            Assert.All(fore.Markers, m => Assert.Equal("", m.Name));
        }
        // Motive's rigid body keeps its id 3; our ids never collide with it.
        Assert.Equal(3, Assert.IsType<RigidBodyDescription>(decoded.Descriptions[2]).Id);
    }

    private static ModelDefinitionsMessage Decode(ModelDefinitionsMessage message, NatNetVersion v)
    {
        var packet = message.ToPacket(v);
        Assert.True(NatNetPacket.TryRead(packet, out var p).IsSuccess);
        var r = ModelDefinitionsMessage.TryRead(p.Payload, v, out var decoded, out var consumed);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(p.Payload.Length, consumed);
        return decoded;
    }

    [Fact]
    public void OurIds_SkipIdsTheUpstreamUses()
    {
        var upstream = new ModelDefinitionsMessage(
        [
            .. BodyFrames.ArmDefinitions().Descriptions,
            new RigidBodyDescription("Prop", Ours, -1, Vector3.Zero, []),
            new SkeletonDescription("Actor", Ours + 2, []),
        ]);
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        var frame = new FrameOfData();
        p.Process(BodyFrames.FillArm(frame, 1), upstream);
        Assert.Equal(Ours + 1, frame.Skeletons[0].Id);
        Assert.Equal([Ours + 3, Ours + 4], frame.RigidBodies.AsSpan().ToArray().Select(b => b.Id));
    }

    /// <summary>A pose source whose model swaps at given frames, as an online learner's does.</summary>
    private sealed class SwappingPoses : IFrameStage, IBodyPoseSource
    {
        private readonly BodyModel _a = new([new BodySegment("A", [new SegmentMarker("Wand:Marker1", Vec3.Zero, double.NaN)], RigidTransform.Missing)], []);
        private readonly BodyModel _b = new(
            [
                new BodySegment("B1", [new SegmentMarker("Wand:Marker1", Vec3.Zero, double.NaN)], RigidTransform.Missing),
                new BodySegment("B2", [new SegmentMarker("Wand:Marker2", Vec3.Zero, double.NaN)], RigidTransform.Missing),
            ], []);
        private readonly RigidTransform[] _poses = [RigidTransform.Identity, RigidTransform.Identity];
        private readonly bool[] _tracked = [true, true];
        private readonly double[] _errors = [0.001, 0.001];
        private long _frames;

        public FrameStagePoint Point => FrameStagePoint.RigidBody;

        public BodyModel? Model => _frames <= 20 ? null : _frames <= 50 ? _a : _b;

        public int ModelVersion => _frames <= 20 ? 0 : _frames <= 50 ? 1 : 2;

        private int Count => Model?.Segments.Count ?? 0;

        public ReadOnlySpan<RigidTransform> RigidPoses => _poses.AsSpan(0, Count);

        public ReadOnlySpan<bool> Tracked => _tracked.AsSpan(0, Count);

        public ReadOnlySpan<double> MeanMarkerErrorMetres => _errors.AsSpan(0, Count);

        public ReadOnlySpan<RigidTransform> SkeletonPoses => RigidPoses;

        public ReadOnlySpan<bool> Placed => default;

        public void Process(MarkerFrame frame, RepairContext context) => _frames++;

        public void Reset()
        {
        }
    }

    [Fact]
    public void ModelSwap_SetsTheTrackedModelsChangedBitOnce_AndTheServedDefinitionsFollow()
    {
        var defs = BodyFrames.WandDefinitions();
        var p = new NatNetRepairProcessor(RepairOptions.Default, _ => [new SwappingPoses()], BodyFrames.RateHz, bodies: NatNetBodyOptions.Default);
        var frame = new FrameOfData();
        var flagged = new List<int>();
        var served = new List<string>();
        for (var f = 1; f <= 80; f++)
        {
            p.Process(BodyFrames.FillWand(frame, f), defs);
            if ((frame.Params & FrameParams.TrackedModelsChanged) != 0)
            {
                flagged.Add(f);
            }
            served.Add(p.ServedDefinitions is null ? "-" : string.Join(",", p.ServedDefinitions.Descriptions.OfType<RigidBodyDescription>().Select(d => d.Name)));
            Assert.Equal(f <= 20 ? 1 : f <= 50 ? 2 : 3, frame.RigidBodies.Count);
        }
        Assert.Equal(NatNetModelSource.StageFactory, p.ModelSource);
        Assert.Equal([21, 51], flagged);
        Assert.Equal(2, p.ModelsChangedFrames);
        Assert.Equal("-", served[19]);
        Assert.Equal("Wand,MarkerRepair_A", served[20]);
        Assert.Equal("Wand,MarkerRepair_B1,MarkerRepair_B2", served[79]);
    }

    [Fact]
    public void SteadyState_WithRigidBodiesAndSkeleton_AllocatesNothingPerFrame()
    {
        var defs = BodyFrames.ArmDefinitions();
        var p = Processor(new NatNetBodyOptions { Model = BodyFrames.ArmModel() });
        var frame = new FrameOfData();
        for (var f = 1; f <= 200; f++)
        {
            p.Process(BodyFrames.FillArm(frame, f, f % 50 < 5 ? [1] : []), defs);
        }
        var hidden = new[] { 1 };
        var none = Array.Empty<int>();
        // The processor must see increasing frame numbers, so each probe run goes on where the last one stopped:
        // 200 frames, four whole cycles of the occlusion pattern (f % 50), so every run does the same work.
        var next = 201;
        var allocated = AllocationProbe.Least(() =>
        {
            for (var end = next + 200; next < end; next++)
            {
                p.Process(BodyFrames.FillArm(frame, next, next % 50 < 5 ? hidden : none), defs);
            }
        });
        Assert.Equal(4, p.BodiesAddedLastFrame); // two rigid bodies and two bones
        Assert.Equal(0, allocated);
    }

    [Fact]
    public void DefinitionsBuilder_SkipsOurOwnRigidBodies_AndSaysWhySkeletonMarkersAreNotAttached()
    {
        var defs = new ModelDefinitionsMessage(
        [
            .. BodyFrames.WandDefinitions().Descriptions,
            new RigidBodyDescription("MarkerRepair_Wand", Ours, -1, Vector3.Zero, [.. BodyFrames.WandOffsets.Select(o => new RigidBodyMarkerDescription(o, 0, ""))]),
            new MarkerSetDescription("Actor", ["HeadTop", "HeadFront", "HeadSide"]),
            new SkeletonDescription("Actor", 5, [new RigidBodyDescription("Hip", 1, 0, Vector3.Zero, [])]),
        ]);
        var layout = MarkerLayout.Build(defs, 4);
        var built = DefinitionsModelBuilder.Build(defs, layout);
        Assert.NotNull(built.Model);
        Assert.Equal("Wand", Assert.Single(built.Model.Segments).Name);
        Assert.Contains("skeleton Actor (3 markers) not used", built.Summary, StringComparison.Ordinal);
        Assert.Equal(BodyFrames.ToVec3(BodyFrames.WandOffsets[3]), built.Model.Segments[0].Markers[3].LocalPositionMetres);
    }
}
