using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Pipeline;

public sealed class RepairSessionTests
{
    private static void Load(MarkerFrame frame, Take take, int f)
    {
        frame.FrameNumber = take.FirstFrame + f;
        frame.TimestampSeconds = f / take.FrameRateHz;
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var p = take.Get(f, m);
            if (p.IsValid)
            {
                frame.SetMeasured(m, p);
            }
            else
            {
                frame.SetMissing(m);
            }
        }
    }

    private static Take LinearTake(double rate, int frames, Vec3 velocity)
    {
        var take = new Take(rate, 0, ["a", "b"], frames);
        for (var f = 0; f < frames; f++)
        {
            take.Set(f, 0, new Vec3(0.1, 1.0, 0.2) + velocity * (f / rate));
            take.Set(f, 1, new Vec3(-0.3, 1.2, 0.0));
        }
        return take;
    }

    [Fact]
    public void Process_FrameOfAnotherLayout_Throws()
    {
        var session = new RepairSession(["a", "b"], 100, RepairOptions.Default);
        Assert.Throws<ArgumentException>(() => session.Process(new MarkerFrame(3)));
    }

    [Fact]
    public void Process_Gap_IsPredictedWithGrowingSdThenUnavailableAfterMaxGapFrames()
    {
        var options = RepairOptions.Default with { MaxGapFrames = 30, MaxSdMetres = double.PositiveInfinity };
        var truth = SyntheticMotion.Truth(4, 600, 100, 3);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 4);
        Corruption.Gap(take, 2, 300, 100);
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, options);
        var frame = session.CreateFrame();
        var events = new List<RepairEvent>();
        var previousSd = 0.0;
        for (var f = 0; f < take.FrameCount; f++)
        {
            Load(frame, take, f);
            session.Process(frame);
            events.AddRange(session.Events.ToArray());
            if (f is >= 300 and < 330)
            {
                Assert.Equal(SampleProvenance.Predicted, frame.Provenance[2]);
                Assert.True(frame.Positions[2].IsValid);
                Assert.True(frame.SdMetres[2] > previousSd, $"sd must grow through the gap (frame {f})");
                previousSd = frame.SdMetres[2];
            }
            else if (f is >= 330 and < 400)
            {
                Assert.Equal(SampleProvenance.Unavailable, frame.Provenance[2]);
                Assert.False(frame.Positions[2].IsValid);
                Assert.True(float.IsNaN(frame.SdMetres[2]));
            }
            else if (f >= 400)
            {
                Assert.Equal(SampleProvenance.Measured, frame.Provenance[2]);
            }
        }
        Assert.Contains(new RepairEvent(RepairEventKind.GapStart, 2, 301, -1, 0), events);
        Assert.Contains(new RepairEvent(RepairEventKind.HorizonExceeded, 2, 331, -1, 31), events);
        Assert.Contains(new RepairEvent(RepairEventKind.GapEnd, 2, 401, -1, 100), events);
    }

    [Fact]
    public void Process_MaxSd_EndsThePredictionEarlier()
    {
        var take = SyntheticMotion.WithNoise(SyntheticMotion.Truth(3, 600, 100, 5), 0.0005, 1);
        Corruption.Gap(take, 1, 300, 200);
        var loose = TakeRepairer.Repair(take, RepairOptions.Default with { MaxGapFrames = 1000, MaxSdMetres = 1.0 });
        var tight = TakeRepairer.Repair(take, RepairOptions.Default with { MaxGapFrames = 1000, MaxSdMetres = 0.005 });
        Assert.True(tight.Counts[1].Unavailable > 0);
        Assert.True(tight.Counts[1].Unavailable > loose.Counts[1].Unavailable);
        for (var f = 300; f < 500; f++)
        {
            var i = f * 3 + 1;
            if (tight.Output.Provenance![i] == SampleProvenance.Predicted)
            {
                Assert.True(tight.Output.Residuals![i] <= 0.005f);
            }
        }
    }

    [Theory]
    [InlineData(RepairTimeSource.FrameNumbers)]
    [InlineData(RepairTimeSource.Timestamps)]
    public void Process_DroppedFrames_AreALongerDt(RepairTimeSource source)
    {
        // 1 m/s along x at 100 Hz; frames 50 to 52 never arrive.
        var take = LinearTake(100, 80, new Vec3(1, 0, 0));
        var session = new RepairSession(take.MarkerNames, 100, RepairOptions.Default with { TimeSource = source });
        var frame = session.CreateFrame();
        for (var f = 0; f < 80; f++)
        {
            if (f is >= 50 and <= 52)
            {
                continue;
            }
            Load(frame, take, f);
            session.Process(frame);
            if (f == 53)
            {
                Assert.Equal(0.04, session.Context.DtSeconds, 1e-9);
                // Predicted four frames ahead (40 mm); one frame's dt would miss by 30 mm.
                Assert.True(Vec3.Distance(session.Context.PredictedPositions[0], take.Get(53, 0)) < 0.001);
                Assert.Equal(MeasurementStatus.Accepted, session.Context.Status[0]);
                Assert.Empty(session.Events.ToArray());
            }
            Assert.Equal(SampleProvenance.Measured, frame.Provenance[0]);
        }
    }

    [Theory]
    [InlineData(120.0)]
    [InlineData(50.0)]
    public void Process_TrueFastMove_IsReacquiredAtItsSecondFrame(double rate)
    {
        // At rest for two seconds, then 3 m/s: the first frame looks like a jump and is replaced by the
        // prediction; the second shows a track continuing from the last position and passes through.
        var frames = (int)(3 * rate);
        var onset = (int)(2 * rate);
        var take = new Take(rate, 0, ["a"], frames);
        for (var f = 0; f < frames; f++)
        {
            var t = Math.Max(0, (f - onset) / rate);
            take.Set(f, 0, new Vec3(0.2 + 3.0 * t, 1.0, 0.0));
        }
        take = SyntheticMotion.WithNoise(take, 0.0003, 2);
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        var replaced = 0;
        for (var f = onset; f < frames; f++)
        {
            if (result.Output.Provenance![f] != SampleProvenance.Measured)
            {
                replaced++;
                Assert.True(f <= onset + 1, $"frame {f} replaced");
            }
        }
        Assert.True(replaced <= 1, $"{replaced} frames replaced");
        if (replaced == 1)
        {
            Assert.Contains(result.Events, e => e.Kind == RepairEventKind.Reacquired && e.Frames == 2);
        }
    }

    [Fact]
    public void Process_TenFrameSpike_StaysRejectedThenTheTrackResumes()
    {
        var truth = SyntheticMotion.Truth(6, 600, 120, 8, amplitudeScale: 0.3);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 9);
        for (var f = 400; f < 410; f++)
        {
            take.Set(f, 3, take.Get(f, 3) + new Vec3(0, 0.05, 0));
        }
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        for (var f = 395; f < 420; f++)
        {
            var expected = f is >= 400 and < 410 ? SampleProvenance.Corrected : SampleProvenance.Measured;
            Assert.True(expected == result.Output.Provenance![f * 6 + 3], $"frame {f}: {result.Output.Provenance![f * 6 + 3]}; events {string.Join(", ", result.Events.Where(e => e.Marker == 3))}");
            if (f is >= 400 and < 410)
            {
                var error = Vec3.Distance(result.Output.Get(f, 3), truth.Get(f, 3));
                Assert.True(error < 0.01, $"frame {f}: {error * 1000:F1} mm from the truth");
            }
        }
        Assert.Contains(new RepairEvent(RepairEventKind.Jump, 3, 401, -1, 0), result.Events);
        Assert.Contains(new RepairEvent(RepairEventKind.JumpEnd, 3, 411, -1, 10), result.Events);
    }

    [Fact]
    public void Process_TimeGoingBackwards_ResetsAndKeepsRunning()
    {
        var take = LinearTake(100, 50, new Vec3(0.5, 0, 0));
        var session = new RepairSession(take.MarkerNames, 100, RepairOptions.Default);
        var frame = session.CreateFrame();
        for (var f = 0; f < 50; f++)
        {
            Load(frame, take, f);
            session.Process(frame);
        }
        Load(frame, take, 10);
        session.Process(frame);
        Assert.Contains(session.Events.ToArray(), e => e.Kind == RepairEventKind.Reset);
        Assert.Equal(SampleProvenance.Measured, frame.Provenance[0]);
        Assert.Equal(take.Get(10, 0), frame.Positions[0]);
    }

    [Fact]
    public void Process_OccludedFlag_IsMissingEvenWithAPosition()
    {
        var session = new RepairSession(["a"], 100, RepairOptions.Default);
        var frame = session.CreateFrame();
        for (var f = 0; f < 20; f++)
        {
            frame.FrameNumber = f;
            frame.SetMeasured(0, new Vec3(0, 1, 0));
            if (f == 19)
            {
                frame.Measured[0] = false; // occluded, stale position left in the slot
                frame.Positions[0] = new Vec3(5, 5, 5);
            }
            session.Process(frame);
        }
        Assert.Equal(SampleProvenance.Predicted, frame.Provenance[0]);
        Assert.True(Vec3.Distance(frame.Positions[0], new Vec3(0, 1, 0)) < 0.001);
    }

    [Fact]
    public void Process_RigidStageOffer_IsCombinedWithTheFilterAtTheGapStart_ThenCarriesTheGap()
    {
        var take = SyntheticMotion.WithNoise(SyntheticMotion.Truth(3, 400, 100, 1), 0.0005, 2);
        var truth = SyntheticMotion.Truth(3, 400, 100, 1);
        Corruption.Gap(take, 0, 200, 100);
        var stage = new OracleStage(truth, 0, 0.001);
        var result = TakeRepairer.Repair(take, RepairOptions.Default, null, _ => [stage]);
        var filterOnly = TakeRepairer.Repair(take, RepairOptions.Default);
        // The gap's first frame: the filter still judges on its own, so its one-step prediction and the offer are
        // combined by inverse variance (the result lies between them, no less certain than the offer / sqrt 2).
        var combined = result.Output.Get(200, 0);
        var prediction = filterOnly.Output.Get(200, 0);
        var offer = truth.Get(200, 0);
        Assert.Equal(SampleProvenance.RigidBody, result.Output.Provenance![200 * 3]);
        Assert.True(Vec3.Distance(combined, prediction) + Vec3.Distance(combined, offer) <= Vec3.Distance(prediction, offer) + 1e-9);
        Assert.True(Vec3.Distance(combined, offer) < Vec3.Distance(prediction, offer));
        Assert.InRange(result.Output.Residuals![200 * 3], 0.001f * 0.7071f, 0.001f);
        // From then on the filter is fed the estimates and only echoes them: the offer alone carries the gap.
        for (var f = 201; f < 300; f++)
        {
            Assert.Equal(SampleProvenance.RigidBody, result.Output.Provenance![f * 3]);
            Assert.Equal(truth.Get(f, 0), result.Output.Get(f, 0));
            Assert.Equal(0.001f, result.Output.Residuals![f * 3]);
        }
        Assert.Equal(100, result.Counts[0].Filled);
        Assert.True(stage.Calls == 400);
    }

    [Fact]
    public void Process_StageRejection_ReplacesTheMeasurementByThePrediction()
    {
        var take = SyntheticMotion.WithNoise(SyntheticMotion.Truth(2, 300, 100, 4), 0.0005, 5);
        var stage = new RejectingStage(1, 150);
        var result = TakeRepairer.Repair(take, RepairOptions.Default, null, _ => [stage]);
        Assert.Equal(SampleProvenance.Corrected, result.Output.Provenance![150 * 2 + 1]);
        Assert.Equal(SampleProvenance.Measured, result.Output.Provenance![151 * 2 + 1]);
        Assert.Contains(new RepairEvent(RepairEventKind.StageRejected, 1, 151, -1, 0), result.Events);
    }

    [Fact]
    public void Process_IdentifyStage_RelabelsAReturningAnonymousMarker()
    {
        var session = new RepairSession(["a", "b"], 100, RepairOptions.Default, [new RelabelStage()]);
        var frame = session.CreateFrame();
        for (var f = 0; f < 40; f++)
        {
            frame.FrameNumber = f;
            frame.ClearAnonymous();
            frame.SetMeasured(0, new Vec3(0, 1, 0));
            var b = new Vec3(0.01 * f, 0.5, 0);
            if (f < 30)
            {
                frame.SetMeasured(1, b);
            }
            else
            {
                frame.SetMissing(1);
                frame.TryAddAnonymous(b, 1000 + f);
            }
            session.Process(frame);
            if (f >= 30)
            {
                Assert.Equal(SampleProvenance.Relabelled, frame.Provenance[1]);
                Assert.Equal(b, frame.Positions[1]);
                Assert.Equal(0, frame.AnonymousCount);
            }
        }
    }

    [Fact]
    public void Process_SteadyState_AllocatesNothing()
    {
        var truth = SyntheticMotion.Truth(41, 2400, 120, 12);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 13);
        Corruption.Spikes(take, 60, 14);
        for (var m = 0; m < 41; m += 5)
        {
            Corruption.Gap(take, m, 600 + 37 * m, 50 + m);
        }
        Corruption.Swap(take, 3, Corruption.Nearest(truth, 3, 1500), 1500, 40);
        // The measured body is frames 300 to the end of a session that has already seen frames 0-299. To repeat
        // it, every probe call takes the next of several sessions, each made and given frames 0-299 beforehand,
        // outside the measured calls. The warm-up calls (which replace a whole warm-up session) run every code
        // path of the take (gaps, spikes, the swap), so the measured calls see no one-time costs of the runtime
        // (type loading, tiered JIT), whatever ran before in this process.
        var warmUps = 4;
        var runs = 3;
        var sessions = new RepairSession[warmUps + runs];
        var frames = new MarkerFrame[sessions.Length];
        for (var s = 0; s < sessions.Length; s++)
        {
            sessions[s] = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default);
            frames[s] = sessions[s].CreateFrame();
            for (var f = 0; f < 300; f++)
            {
                Load(frames[s], take, f);
                sessions[s].Process(frames[s]);
            }
        }
        var next = 0;
        var allocated = AllocationProbe.Least(() =>
        {
            var session = sessions[next];
            var frame = frames[next];
            next++;
            for (var f = 300; f < take.FrameCount; f++)
            {
                Load(frame, take, f);
                session.Process(frame);
            }
        }, warmUps, runs);
        Assert.Equal(sessions.Length, next);
        Assert.Equal(0, allocated);
    }

    /// <summary>Offers the true position of one marker with a given sd, as a rigid-body stage would.</summary>
    private sealed class OracleStage(Take truth, int marker, double sd) : IFrameStage
    {
        public int Calls { get; private set; }

        public FrameStagePoint Point => FrameStagePoint.RigidBody;

        public void Process(MarkerFrame frame, RepairContext context)
        {
            Calls++;
            var f = (int)(context.FrameNumber - truth.FirstFrame);
            context.OfferEstimate(marker, truth.Get(f, marker), sd, SampleProvenance.RigidBody);
        }

        public void Reset()
        {
        }
    }

    private sealed class RejectingStage(int marker, int frameIndex) : IFrameStage
    {
        public FrameStagePoint Point => FrameStagePoint.RigidBody;

        public void Process(MarkerFrame frame, RepairContext context)
        {
            if (context.FrameNumber == frameIndex + 1)
            {
                Assert.True(context.RejectMeasurement(marker));
            }
        }

        public void Reset()
        {
        }
    }

    /// <summary>Gives a missing marker the nearest anonymous marker within 50 mm of its prediction.</summary>
    private sealed class RelabelStage : IFrameStage
    {
        public FrameStagePoint Point => FrameStagePoint.Identify;

        public void Process(MarkerFrame frame, RepairContext context)
        {
            for (var m = 0; m < context.MarkerCount; m++)
            {
                if (context.Status[m] != MeasurementStatus.Missing || !context.Tracked[m])
                {
                    continue;
                }
                for (var a = 0; a < frame.AnonymousCount; a++)
                {
                    if (Vec3.Distance(frame.AnonymousPositions[a], context.PredictedPositions[m]) < 0.05)
                    {
                        Assert.True(context.Relabel(m, frame.AnonymousPositions[a]));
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
