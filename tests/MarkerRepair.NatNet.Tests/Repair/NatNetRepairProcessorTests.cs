using System.Numerics;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Repair;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Repair;

public sealed class NatNetRepairProcessorTests
{
    private const LabeledMarkerParams Filled = LabeledMarkerParams.Occluded | LabeledMarkerParams.ModelSolved | LabeledMarkerParams.HasModel;
    private const LabeledMarkerParams MeasuredBits = LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel;

    private static NatNetRepairProcessor Processor(Func<IReadOnlyList<string>, IReadOnlyList<IFrameStage>>? stages = null, int spare = NatNetRepairProcessor.DefaultSpareSlots) =>
        new(RepairOptions.Default, stages, RepairFrames.RateHz, spare);

    /// <summary>Runs frames 1..<paramref name="count"/> with every marker present.</summary>
    private static void WarmUp(NatNetRepairProcessor p, ModelDefinitionsMessage defs, FrameOfData frame, int count = 60)
    {
        for (var f = 1; f <= count; f++)
        {
            p.Process(RepairFrames.Fill(frame, f), defs);
        }
    }

    [Fact]
    public void HiddenMarker_ReappearsWithTheSameId_ModelSolvedAndOccludedBits_AndTheEstimateAsResidual()
    {
        var defs = RepairFrames.Definitions();
        var p = Processor();
        var frame = new FrameOfData();
        WarmUp(p, defs, frame);

        var lastResidual = 0f;
        for (var f = 61; f <= 70; f++)
        {
            p.Process(RepairFrames.Fill(frame, f, 1), defs);
            Assert.Equal(RepairFrames.MarkerCount, frame.LabeledMarkers.Count);
            var b = RepairFrames.Find(frame, RepairFrames.IdOf(1));
            Assert.NotNull(b);
            Assert.Equal(Filled, b.Value.Params);
            Assert.Equal(0.014f, b.Value.Size);
            var error = (b.Value.Position - RepairFrames.Truth(1, f)).Length();
            // Constant velocity: the prediction is exact but for the filter's velocity fade while coasting.
            Assert.True(error < (f <= 63 ? 0.0005f : 0.003f), $"frame {f}: filled marker {error * 1000:0.00} mm from the truth");
            Assert.True(b.Value.Residual > lastResidual && b.Value.Residual < 0.05f, $"residual {b.Value.Residual}: the estimate's standard deviation in metres, growing through the gap");
            lastResidual = b.Value.Residual;
            Assert.Equal(1, p.MarkersRepairedLastFrame);

            // The marker-set sections carry the filled value too (Derrick entry 1, all entry 1).
            Assert.Equal(b.Value.Position, frame.GetMarkerSetMarkers(0)[1]);
            Assert.Equal(b.Value.Position, frame.GetMarkerSetMarkers(1)[1]);
            for (var m = 0; m < RepairFrames.MarkerCount; m++)
            {
                if (m != 1)
                {
                    Assert.Equal(RepairFrames.Measured(m, f), RepairFrames.Find(frame, RepairFrames.IdOf(m)));
                }
            }
        }
        Assert.Equal(10, p.MarkersRepaired);
        Assert.Equal(70, p.FramesProcessed);
        Assert.Contains("10 in all", p.FormatStatus(), StringComparison.Ordinal);
    }

    [Fact]
    public void MeasuredFrame_PassesThroughBitForBit_AndEncodesToTheSameBytes()
    {
        var defs = RepairFrames.Definitions();
        var p = Processor();
        var frame = new FrameOfData();
        var reference = new FrameOfData();
        var rng = new Random(5);
        var before = new byte[NatNetLimits.MaxPacketBytes];
        var after = new byte[NatNetLimits.MaxPacketBytes];
        for (var f = 1; f <= 200; f++)
        {
            RepairFrames.Fill(frame, f);
            // Noise of a real capture (0.3 mm) on every measured marker.
            var markers = frame.LabeledMarkers.AsSpan();
            for (var i = 0; i < markers.Length; i++)
            {
                var n = new Vector3((float)rng.NextDouble() - 0.5f, (float)rng.NextDouble() - 0.5f, (float)rng.NextDouble() - 0.5f) * 0.0006f;
                markers[i] = markers[i] with { Position = markers[i].Position + n };
            }
            reference.CopyFrom(frame);
            p.Process(frame, defs);
            var a = reference.TryWrite(before, NatNetVersion.V4_1);
            var b = frame.TryWrite(after, NatNetVersion.V4_1);
            Assert.True(a.IsSuccess && b.IsSuccess);
            Assert.True(before.AsSpan(0, a.BytesWritten).SequenceEqual(after.AsSpan(0, b.BytesWritten)), $"frame {f} changed although every marker was measured");
        }
        Assert.Equal(0, p.MarkersRepaired);
        Assert.Equal(200, p.FramesProcessed);
    }

    [Fact]
    public void UnlabeledMarkers_PassUntouched_AndOccludedFlaggedMarkers_AreRepaired()
    {
        var defs = RepairFrames.Definitions();
        var p = Processor();
        var frame = new FrameOfData();
        WarmUp(p, defs, frame);

        RepairFrames.Fill(frame, 61);
        var unlabeledA = RepairFrames.Unlabeled(50007, new Vector3(3, 0.5f, 3));
        var unlabeledB = RepairFrames.Unlabeled(LabeledMarker.MakeId(0, 50008), new Vector3(-3, 0.5f, 3)) with { Params = LabeledMarkerParams.PointCloudSolved };
        frame.LabeledMarkers.Add(unlabeledA);
        frame.LabeledMarkers.Add(unlabeledB);
        // Upstream sends C flagged occluded, at Motive's own (bad) guess.
        var c = RepairFrames.IdOf(2);
        var index = -1;
        for (var i = 0; i < frame.LabeledMarkers.Count; i++)
        {
            if (frame.LabeledMarkers[i].Id == c)
            {
                index = i;
            }
        }
        frame.LabeledMarkers[index] = frame.LabeledMarkers[index] with { Position = new Vector3(9, 9, 9), Params = LabeledMarkerParams.Occluded | LabeledMarkerParams.HasModel };

        p.Process(frame, defs);

        Assert.Equal(RepairFrames.MarkerCount + 2, frame.LabeledMarkers.Count);
        Assert.Equal(unlabeledA, frame.LabeledMarkers[RepairFrames.MarkerCount]);
        Assert.Equal(unlabeledB, frame.LabeledMarkers[RepairFrames.MarkerCount + 1]);
        var repaired = frame.LabeledMarkers[index];
        Assert.Equal(c, repaired.Id);
        Assert.Equal(Filled, repaired.Params);
        Assert.True((repaired.Position - RepairFrames.Truth(2, 61)).Length() < 0.002f, "the occluded flag makes it a missing measurement, repaired");
        Assert.Equal(1, p.MarkersRepairedLastFrame);
    }

    [Fact]
    public void DefinitionsChange_StartsANewLayoutAndSession_SameDefinitionsKeepIt()
    {
        var p = Processor();
        var frame = new FrameOfData();
        var defs = RepairFrames.Definitions();
        WarmUp(p, defs, frame);
        Assert.Equal(1, p.SessionsStarted);
        Assert.Equal(4, p.Layout.DefinedCount);
        var session = p.Session;

        // The same content in a new message (Motive answering a new request): the session carries on.
        var again = RepairFrames.Definitions();
        p.Process(RepairFrames.Fill(frame, 61, 1), again);
        Assert.Same(session, p.Session);
        Assert.NotNull(RepairFrames.Find(frame, RepairFrames.IdOf(1)));

        // A fifth marker in the set: new layout, new session, and no history for the hidden marker.
        var changed = new ModelDefinitionsMessage(
        [
            new MarkerSetDescription("Derrick", [.. RepairFrames.Names, "E"]),
            new MarkerSetDescription("all", ["Derrick:A", "Derrick:B", "Derrick:C", "Derrick:D", "Derrick:E"]),
        ]);
        p.Process(RepairFrames.Fill(frame, 62, 1), changed);
        Assert.Equal(2, p.SessionsStarted);
        Assert.NotSame(session, p.Session);
        Assert.Equal(5, p.Layout.DefinedCount);
        Assert.Equal("Derrick:E", p.Session!.MarkerNames[4]);
        Assert.Null(RepairFrames.Find(frame, RepairFrames.IdOf(1)));
        Assert.Equal(3, frame.LabeledMarkers.Count);
    }

    [Fact]
    public void SteadyState_AllocatesNothingPerFrame()
    {
        var defs = RepairFrames.Definitions();
        var p = Processor();
        var frame = new FrameOfData();
        var hiddenB = new[] { 1 };
        var hiddenBd = new[] { 1, 3 };
        var none = Array.Empty<int>();
        void Run(int f)
        {
            var hidden = (f / 20 % 3) switch { 0 => none, 1 => hiddenB, _ => hiddenBd };
            RepairFrames.Fill(frame, f, hidden);
            frame.LabeledMarkers.Add(RepairFrames.Unlabeled(50_000 + (f % 7), new Vector3(2, 1, f * 0.001f)));
            frame.LabeledMarkers.Add(new LabeledMarker(LabeledMarker.MakeId(9, 1), RepairFrames.Truth(0, f) + Vector3.UnitY, 0.014f, MeasuredBits, 0));
        }
        for (var f = 1; f <= 300; f++)
        {
            Run(f);
            p.Process(frame, defs);
        }
        // The processor must see increasing frame numbers, so each probe run goes on where the last one stopped:
        // 500 frames as before. The frame's filling (Run: clears and refills the frame's own arrays, allocating
        // nothing once they have grown) is measured too now, not only Process: a probe run is one block of frames.
        var next = 301;
        var allocated = AllocationProbe.Least(() =>
        {
            for (var end = next + 500; next < end; next++)
            {
                Run(next);
                p.Process(frame, defs);
            }
        });
        Assert.Equal(0, allocated);
        Assert.True(p.MarkersRepaired > 100, "the measured frames included repairs");
        Assert.Equal(1, p.Layout.SpareUsed);
    }

    [Fact]
    public void UndescribedIds_GetSpareSlots_AndAreRepaired_UpToTheCap()
    {
        var p = Processor(spare: 1);
        var frame = new FrameOfData();
        var stray = LabeledMarker.MakeId(7, 3);
        var other = LabeledMarker.MakeId(7, 4);
        LabeledMarker Stray(int id, int f) => new(id, RepairFrames.Truth(0, f) + new Vector3(0, id == stray ? 0.5f : 0.8f, 0), 0.02f, MeasuredBits | LabeledMarkerParams.Active, 0.0002f);
        for (var f = 1; f <= 60; f++)
        {
            frame.Clear();
            frame.FrameNumber = f;
            frame.Timestamp = f / RepairFrames.RateHz;
            frame.LabeledMarkers.Add(Stray(stray, f));
            frame.LabeledMarkers.Add(Stray(other, f));
            p.Process(frame, null);
        }
        Assert.Equal(1, p.Layout.SpareUsed);
        Assert.Equal(60, p.MarkersWithoutSlot);

        frame.Clear();
        frame.FrameNumber = 61;
        frame.Timestamp = 61 / RepairFrames.RateHz;
        p.Process(frame, null);
        var filled = Assert.Single(frame.LabeledMarkers.AsSpan().ToArray());
        Assert.Equal(stray, filled.Id);
        Assert.Equal(Filled | LabeledMarkerParams.Active, filled.Params);
        Assert.Equal(0.02f, filled.Size);
        Assert.True((filled.Position - Stray(stray, 61).Position).Length() < 0.002f);
    }

    [Fact]
    public void DroppedFrames_AreALongerTimeStep()
    {
        var defs = RepairFrames.Definitions();
        var p = Processor();
        var frame = new FrameOfData();
        WarmUp(p, defs, frame);
        // Frames 61..65 never arrive; at 66 marker B is hidden: its prediction must cover six frame periods.
        p.Process(RepairFrames.Fill(frame, 66, 1), defs);
        var b = RepairFrames.Find(frame, RepairFrames.IdOf(1))!.Value;
        var error = (b.Position - RepairFrames.Truth(1, 66)).Length();
        var oneStepError = (RepairFrames.Truth(1, 61) - RepairFrames.Truth(1, 66)).Length();
        Assert.True(oneStepError > 0.02f);
        Assert.True(error < 0.002f, $"prediction across dropped frames {error * 1000:0.00} mm from the truth");
    }

    [Fact]
    public void FrameRate_IsInferredFromTimestamps_FramesBeforeItPassUnchanged()
    {
        var defs = RepairFrames.Definitions();
        var p = new NatNetRepairProcessor(RepairOptions.Default);
        var frame = new FrameOfData();
        Assert.True(double.IsNaN(p.FrameRateHz));
        WarmUp(p, defs, frame);
        Assert.Equal(RepairFrames.RateHz, p.FrameRateHz, 6);
        Assert.Equal(FrameRateEstimator.SpanFrames, p.FramesPassedThrough);
        Assert.Equal(60 - FrameRateEstimator.SpanFrames, p.FramesProcessed);
        p.Process(RepairFrames.Fill(frame, 61, 2), defs);
        Assert.Equal(Filled, RepairFrames.Find(frame, RepairFrames.IdOf(2))!.Value.Params);
    }

    [Fact]
    public void FrameRate_WithoutTimestamps_FallsBackToTheDefault()
    {
        var p = new NatNetRepairProcessor(RepairOptions.Default);
        var frame = new FrameOfData();
        for (var f = 1; f <= FrameRateEstimator.GiveUpFrames + 1; f++)
        {
            RepairFrames.Fill(frame, f);
            frame.Timestamp = 0;
            p.Process(frame, RepairFrames.Definitions());
        }
        Assert.Equal(NatNetRepairProcessor.DefaultFrameRateHz, p.FrameRateHz);
        Assert.True(p.FramesProcessed >= 1);
    }

    [Fact]
    public void RelabelledUnlabeledMarker_IsEmittedUnderItsLabel_AndLeavesTheUnlabeledList()
    {
        var defs = RepairFrames.Definitions();
        IReadOnlyList<string>? names = null;
        var p = Processor(n =>
        {
            names = n;
            return [new NearestRelabel()];
        });
        var frame = new FrameOfData();
        WarmUp(p, defs, frame);
        Assert.NotNull(names);
        Assert.Equal(["Derrick:A", "Derrick:B", "Derrick:C", "Derrick:D"], names!.Take(4));

        // B comes back unlabeled (near its prediction); another unlabeled marker is far from everything.
        RepairFrames.Fill(frame, 61, 1);
        var returning = RepairFrames.Unlabeled(50100, RepairFrames.Truth(1, 61));
        var far = RepairFrames.Unlabeled(50101, new Vector3(5, 5, 5));
        frame.LabeledMarkers.Add(returning);
        frame.LabeledMarkers.Add(far);
        p.Process(frame, defs);

        Assert.Equal(RepairFrames.MarkerCount + 1, frame.LabeledMarkers.Count);
        Assert.Null(RepairFrames.Find(frame, 50100));
        Assert.Equal(far, RepairFrames.Find(frame, 50101));
        var b = RepairFrames.Find(frame, RepairFrames.IdOf(1))!.Value;
        Assert.Equal(returning.Position, b.Position);
        Assert.Equal(MeasuredBits, b.Params);
        Assert.Equal(returning.Residual, b.Residual);
        Assert.Equal(returning.Size, b.Size);
    }

    [Fact]
    public void RealMotiveCapture_DefinitionsGiveRigidBodyIds_AndAMeasuredFrameIsUnchanged()
    {
        var defsPacket = Protocol.NatNetCaptures.Payload(Protocol.NatNetCaptures.Read(Protocol.NatNetCaptures.PythonNatNet + "modeldef_packet_v3.bin"));
        Assert.True(ModelDefinitionsMessage.TryRead(defsPacket, NatNetVersion.V3_0, out var defs, out _).IsSuccess);
        var layout = MarkerLayout.Build(defs, 0);
        Assert.Equal(5, layout.DefinedCount);
        for (var k = 0; k < 5; k++)
        {
            Assert.True(layout.TryGetSlot(LabeledMarker.MakeId(2, k + 1), out var slot));
            Assert.Equal(k, slot);
        }
        Assert.Equal("RaceQuad:Marker1", layout.Names[0]);
        Assert.Equal([0, 1, 2, 3, 4], layout.MarkerSetSlots("all")!);

        var framePacket = Protocol.NatNetCaptures.Payload(Protocol.NatNetCaptures.Read(Protocol.NatNetCaptures.PythonNatNet + "mocapframe_packet_v3.bin"));
        var frame = new FrameOfData();
        Assert.True(FrameOfData.TryRead(framePacket, NatNetVersion.V3_0, frame, out _).IsSuccess);
        var expected = frame.LabeledMarkers.AsSpan().ToArray();
        var p = Processor();
        p.Process(frame, defs);
        Assert.Equal(expected, frame.LabeledMarkers.AsSpan().ToArray());
        Assert.Equal(1, p.FramesProcessed);
        Assert.Equal(0, p.Layout.SpareUsed);
    }

    [Fact]
    public void Constructor_RejectsBadArguments()
    {
        Assert.Throws<ArgumentOutOfRangeException>(() => new NatNetRepairProcessor(RepairOptions.Default, frameRateHz: 0));
        Assert.Throws<ArgumentOutOfRangeException>(() => new NatNetRepairProcessor(RepairOptions.Default, spareSlots: -1));
        Assert.Throws<ArgumentOutOfRangeException>(() => new NatNetRepairProcessor(RepairOptions.Default with { MaxGapFrames = -3 }));
    }

    /// <summary>A test identify stage: gives each missing tracked marker the nearest unlabeled marker within 20 mm of its prediction.</summary>
    private sealed class NearestRelabel : IFrameStage
    {
        public FrameStagePoint Point => FrameStagePoint.Identify;

        public void Process(MarkerFrame frame, RepairContext context)
        {
            for (var i = 0; i < context.MarkerCount; i++)
            {
                if (context.Status[i] != MeasurementStatus.Missing || !context.Tracked[i])
                {
                    continue;
                }
                var predicted = context.PredictedPositions[i];
                for (var a = 0; a < frame.AnonymousCount; a++)
                {
                    if (Vec3.Distance(frame.AnonymousPositions[a], predicted) < 0.02 && context.Relabel(i, frame.AnonymousPositions[a]))
                    {
                        frame.RemoveAnonymousAt(a);
                        break;
                    }
                }
            }
        }

        public void Reset()
        {
        }
    }
}
