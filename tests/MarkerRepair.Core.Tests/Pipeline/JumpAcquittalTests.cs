using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Rigid;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>
/// A sudden acceleration that the constant-velocity prediction misses fails the paper's jump test, though nothing is
/// wrong with the measurement. With the donor fill's pair statistics beside the filter, the distances to the marker's
/// steadiest partners decide (<see cref="ISwapGeometry.Prefer"/>): when they back the measurement and refute the
/// prediction it passes through unchanged (on the real tennis serve: see the CLI's real-take tests). A spike, which
/// those distances refute, is still rejected.
/// </summary>
public sealed class JumpAcquittalTests
{
    private const double Rate = 50;
    private const int Frames = 400;
    private const int Tip = 0;

    /// <summary>A rigid "forearm" turning about a vertical axis through an elbow: a tip marker 0.35 m out (0) and
    /// three markers within 25 mm of the elbow (1..3); and three markers of a "trunk" that moves on its own (4..6).
    /// The forearm swings <c>swing</c> rad (default 0.3) at <c>hz</c> (default 0.7 Hz). Metres; measured = truth plus
    /// 0.3 mm noise.</summary>
    private sealed class Forearm
    {
        public const int Markers = 7;

        private static readonly Vec3[] ArmOffsets =
        [
            new(0.35, 0, 0), new(0.02, 0, 0.01), new(0, 0.02, -0.01), new(-0.01, -0.005, 0.02),
        ];

        /// <summary>With <c>hand</c>: markers 1..3 sit round the tip, 60 to 80 mm from it in three directions (a hand
        /// cluster), so that their distances to it pin every direction of its position, not only the radial one.</summary>
        private static readonly Vec3[] HandOffsets =
        [
            new(0.35, 0, 0), new(0.29, 0.05, 0), new(0.30, -0.02, 0.06), new(0.28, -0.01, -0.05),
        ];

        public Forearm(int seed, double swing = 0.3, double hz = 0.7, bool hand = false)
        {
            var offsets = hand ? HandOffsets : ArmOffsets;
            var rng = new Random(seed);
            Truth = new Vec3[Frames][];
            Measured = new Vec3[Frames][];
            var elbow = new Vec3(0.3, 1.1, 0.1);
            for (var f = 0; f < Frames; f++)
            {
                var t = f / Rate;
                var rotation = Quat.FromAxisAngle(new Vec3(0, 1, 0), swing * Math.Sin(2 * Math.PI * hz * t));
                var pose = new RigidTransform(rotation, elbow);
                var truth = new Vec3[Markers];
                for (var m = 0; m < offsets.Length; m++)
                {
                    truth[m] = pose.Apply(offsets[m]);
                }
                for (var k = 0; k < 3; k++)
                {
                    truth[4 + k] = new Vec3(-0.1 + (0.08 * k), 1.2 + (0.1 * k), -0.1)
                        + new Vec3(0.04 * Math.Sin((0.9 + k) * t), 0.03 * Math.Sin(0.6 * t), 0.04 * Math.Cos((0.8 + k) * t));
                }
                Truth[f] = truth;
                var measured = new Vec3[Markers];
                for (var m = 0; m < Markers; m++)
                {
                    measured[m] = truth[m] + RandomGeometry.Gaussian(rng, 0.0003);
                }
                Measured[f] = measured;
            }
        }

        public Vec3[][] Truth { get; }

        public Vec3[][] Measured { get; }

        public static string[] Names() => ["TIP", "E1", "E2", "E3", "T4", "T5", "T6"];
    }

    /// <summary>Runs the scene (the tip displaced by <paramref name="spike"/> over <paramref name="spikeFrames"/>);
    /// per frame the tip's output, and the events.</summary>
    private static Vec3[] Run(Forearm scene, IReadOnlyList<IFrameStage> stages, Vec3 spike, Range spikeFrames, int frames, out List<RepairEvent> events)
    {
        var session = new RepairSession(Forearm.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        var tip = new Vec3[Frames];
        events = [];
        var (from, length) = spikeFrames.GetOffsetAndLength(Frames);
        for (var f = 0; f < frames; f++)
        {
            frame.FrameNumber = f;
            frame.TimestampSeconds = f / Rate;
            for (var m = 0; m < Forearm.Markers; m++)
            {
                var p = scene.Measured[f][m];
                frame.SetMeasured(m, m == Tip && f >= from && f < from + length ? p + spike : p, float.NaN);
            }
            session.Process(frame);
            tip[f] = frame.Positions[Tip];
            events.AddRange(session.Events.ToArray());
        }
        return tip;
    }

    /// <summary>The donor fill after <paramref name="frames"/> frames of the scene.</summary>
    private static DonorFillStage Learned(Forearm scene, int frames)
    {
        var stages = RepairStages.WithDonorFill([], Forearm.Markers, Rate);
        Run(scene, stages, Vec3.Zero, 0..0, frames, out _);
        return stages.OfType<DonorFillStage>().Single();
    }

    private static readonly bool[] NoDoubt = new bool[Forearm.Markers];

    private static readonly MeasurementStatus[] AllMeasured = Enumerable.Repeat(MeasurementStatus.Accepted, Forearm.Markers).ToArray();

    [Fact]
    public void Prefer_BacksTheMeasurement_WhenThePredictionBreaksTheDistances_AndThePrediction_ForASpike()
    {
        var scene = new Forearm(5);
        var geometry = (ISwapGeometry)Learned(scene, 200);
        var f = 200;
        var raw = (Vec3[])scene.Measured[f].Clone();
        // 60 mm along the forearm: 60 mm off every distance to the elbow markers.
        var along = (raw[Tip] - raw[1]).Normalized() * 0.06;
        Assert.Equal(1, geometry.Prefer(Tip, raw[Tip], raw[Tip] + along, raw, AllMeasured, NoDoubt));
        Assert.Equal(-1, geometry.Prefer(Tip, raw[Tip] + along, raw[Tip], raw, AllMeasured, NoDoubt));
        // A measurement 6 mm off the elbow distances (whose spread is under a millimetre) against a prediction 90 mm off:
        // backed; 9 mm off, it still fits three times better than the prediction but not well itself: no verdict.
        Assert.Equal(1, geometry.Prefer(Tip, raw[Tip] + (along * 0.1), raw[Tip] + (along * 1.5), raw, AllMeasured, NoDoubt));
        Assert.Equal(0, geometry.Prefer(Tip, raw[Tip] + (along * 0.15), raw[Tip] + (along * 1.5), raw, AllMeasured, NoDoubt));
        // Both fit: no verdict (the filter's own test stands).
        Assert.Equal(0, geometry.Prefer(Tip, raw[Tip], raw[Tip] + new Vec3(0, 0.001, 0), raw, AllMeasured, NoDoubt));
    }

    [Fact]
    public void Prefer_CannotTell_WithoutStatistics_OrWithItsPartnersInDoubt()
    {
        var scene = new Forearm(7);
        var raw = (Vec3[])scene.Measured[200].Clone();
        var along = (raw[Tip] - raw[1]).Normalized() * 0.06;
        Assert.Equal(0, ((ISwapGeometry)Learned(scene, 1)).Prefer(Tip, raw[Tip], raw[Tip] + along, raw, AllMeasured, NoDoubt));

        var geometry = (ISwapGeometry)Learned(scene, 200);
        var doubt = new bool[Forearm.Markers];
        doubt[1] = doubt[2] = doubt[3] = doubt[4] = true;
        // Four of the six partners in doubt (failing the jump test, or in a swap): two are too few for a verdict.
        Assert.Equal(0, geometry.Prefer(Tip, raw[Tip], raw[Tip] + along, raw, AllMeasured, doubt));
        var missing = (MeasurementStatus[])AllMeasured.Clone();
        missing[1] = missing[2] = missing[3] = missing[5] = MeasurementStatus.Missing;
        Assert.Equal(0, geometry.Prefer(Tip, raw[Tip], raw[Tip] + along, raw, missing, NoDoubt));
    }

    [Fact]
    public void Place_PutsTheMarkerWhereItsRigidPartnersCarryIt_AndSeesADisplacementInAnyDirection()
    {
        var scene = new Forearm(5, hand: true);
        var geometry = (ISwapGeometry)Learned(scene, 200);
        var raw = (Vec3[])scene.Measured[200].Clone();
        foreach (var direction in new[] { new Vec3(1, 0, 0), new Vec3(0, 1, 0), new Vec3(0, 0, 1), new Vec3(0.6, -0.8, 0) })
        {
            // Frame 199 was the tip's last trusted frame: the hand cluster carries it to frame 200.
            Assert.True(geometry.Place(Tip, raw[Tip], raw[Tip] + (direction * 0.02), raw, AllMeasured, NoDoubt, 0.0003 * 0.0003, out var measured, out var displaced));
            Assert.True(measured < 11.34, $"the measurement itself: chi-square {measured:F1}");
            Assert.True(displaced > 36, $"20 mm along {direction}: chi-square {displaced:F1}");
        }
    }

    [Fact]
    public void Place_InARunOfRejections_PlacesFromTheLastTrustedFrame_WithTheUncertaintyOfThatAge()
    {
        // The tip spiked at frames 196 to 199 and rejected: at frame 200 it was last trusted at 195, and the stage holds
        // the positions of that frame for the gap (as a run of rejections is to it). The real tip back fits the
        // placement; a 50 mm displacement does not; and the same displacement scores less than it would a frame after
        // a trusted one, since a fill of age 5 is less certain than one of age 1.
        var scene = new Forearm(12, hand: true);
        var spike = new Vec3(0, 0.05, 0);
        var stages = RepairStages.WithDonorFill([], Forearm.Markers, Rate);
        Run(scene, stages, spike, 196..200, 200, out var events);
        Assert.Contains(events, e => e.Kind == RepairEventKind.Jump && e.Marker == Tip && e.FrameNumber == 196);
        Assert.DoesNotContain(events, e => e.Marker == Tip && e.FrameNumber > 196 && e.Kind is RepairEventKind.JumpEnd or RepairEventKind.JumpAcquitted);
        var geometry = (ISwapGeometry)stages.OfType<DonorFillStage>().Single();
        var raw = (Vec3[])scene.Measured[200].Clone();
        var doubt = new bool[Forearm.Markers];
        Assert.True(geometry.Place(Tip, raw[Tip], raw[Tip] + spike, raw, AllMeasured, doubt, 0.0003 * 0.0003, out var back, out var displaced));
        Assert.True(back < 11.34, $"the real tip back: chi-square {back:F1}");
        Assert.True(displaced > 36, $"50 mm off: chi-square {displaced:F1}");

        var fresh = (ISwapGeometry)Learned(scene, 200);
        Assert.True(fresh.Place(Tip, raw[Tip], raw[Tip] + spike, raw, AllMeasured, doubt, 0.0003 * 0.0003, out _, out var displacedAtAgeOne));
        Assert.True(displaced < displacedAtAgeOne, $"age 5: {displaced:F1}, age 1: {displacedAtAgeOne:F1}");
    }

    [Fact]
    public void Place_CannotPlace_WithoutStatistics_OrWithFewerThanThreePartners()
    {
        var scene = new Forearm(9, hand: true);
        var raw = (Vec3[])scene.Measured[200].Clone();
        Assert.False(((ISwapGeometry)Learned(scene, 1)).Place(Tip, raw[Tip], raw[Tip], raw, AllMeasured, NoDoubt, 1e-7, out _, out _));
        var geometry = (ISwapGeometry)Learned(scene, 200);
        var doubt = new bool[Forearm.Markers];
        doubt[1] = doubt[2] = doubt[3] = doubt[4] = true;
        Assert.False(geometry.Place(Tip, raw[Tip], raw[Tip], raw, AllMeasured, doubt, 1e-7, out var measured, out _));
        Assert.True(double.IsNaN(measured));
    }

    [Theory]
    [InlineData(2)]
    [InlineData(4)]
    [InlineData(6)]
    public void Spike_TheDistancesRefute_IsStillRejected_AndTheMarkerBackPassesThroughAtOnce(int frames)
    {
        var scene = new Forearm(6);
        // 60 mm along the forearm: every distance to the elbow markers is about 60 mm off.
        var spike = (scene.Measured[200][Tip] - scene.Measured[200][1]).Normalized() * 0.06;
        var tip = Run(scene, RepairStages.WithDonorFill([], Forearm.Markers, Rate), spike, 200..(200 + frames), Frames, out var events);
        Assert.Contains(events, e => e.Kind == RepairEventKind.Jump && e.Marker == Tip && e.FrameNumber == 200);
        Assert.DoesNotContain(events, e => e.Kind == RepairEventKind.JumpAcquitted && e.Marker == Tip);
        for (var f = 200; f < 200 + frames; f++)
        {
            Assert.True((tip[f] - scene.Truth[f][Tip]).Length < 0.03, $"frame {f}: tip {(tip[f] - scene.Truth[f][Tip]).Length * 1000:F0} mm off");
        }
        // Once the spike is over, the marker's measurements pass through unchanged from the first frame.
        for (var f = 200 + frames; f < Frames; f++)
        {
            Assert.True(tip[f] == scene.Measured[f][Tip], $"frame {f}: tip {(tip[f] - scene.Measured[f][Tip]).Length * 1000:F1} mm off its measurement");
        }
    }

    [Theory]
    [InlineData(0.035, 1)]
    [InlineData(0.035, 2)]
    [InlineData(0.045, 3)]
    public void SmallSpike_IsHeldOff_ForAllItsFrames_ThoughThePredictionGrowsUncertain(double size, int seed)
    {
        // A spike just over the 30 mm floor at 50 Hz, for 10 frames, on the hand cluster's tip: after a frame or two of
        // coasting the prediction's covariance admits it to the gate. The distances to the cluster, which it breaks,
        // keep it held off to its end.
        var scene = new Forearm(seed, hand: true);
        var spike = new Vec3(0, size, 0);
        var tip = Run(scene, RepairStages.WithDonorFill([], Forearm.Markers, Rate), spike, 200..210, Frames, out _);
        for (var f = 200; f < 210; f++)
        {
            Assert.True((tip[f] - scene.Truth[f][Tip]).Length < size / 2, $"frame {f}: tip {(tip[f] - scene.Truth[f][Tip]).Length * 1000:F0} mm off");
        }
        for (var f = 210; f < Frames; f++)
        {
            Assert.True(tip[f] == scene.Measured[f][Tip], $"frame {f}: tip {(tip[f] - scene.Measured[f][Tip]).Length * 1000:F1} mm off its measurement");
        }
    }

    [Theory]
    [InlineData(4)]
    [InlineData(7)]
    [InlineData(10)]
    public void Spike_OnAFastSwing_IsHeldOffThroughout_AndTheMarkerBackPassesThroughAtOnce(int frames)
    {
        // The forearm swings 0.6 rad at 1.2 Hz: the tip at up to 1.6 m/s and 12 m/s^2, near its turn at frame 200, so the
        // filter's prediction coasts 60 to 220 mm off in 4 to 10 frames while a 50 mm spike is held off, and the real
        // marker back is that far from it, further than the spike was. The distances to the hand cluster round the tip
        // decide: the spike is corrected from them and the marker back passes through at once.
        var scene = new Forearm(8, swing: 0.6, hz: 1.2, hand: true);
        var spike = (scene.Measured[200][Tip] - scene.Measured[200][1]).Normalized() * 0.05;
        var tip = Run(scene, RepairStages.WithDonorFill([], Forearm.Markers, Rate), spike, 200..(200 + frames), Frames, out _);
        for (var f = 200; f < 200 + frames; f++)
        {
            Assert.True((tip[f] - scene.Truth[f][Tip]).Length < 0.02, $"frame {f}: tip {(tip[f] - scene.Truth[f][Tip]).Length * 1000:F0} mm off");
        }
        for (var f = 200 + frames; f < Frames; f++)
        {
            Assert.True(tip[f] == scene.Measured[f][Tip], $"frame {f}: tip {(tip[f] - scene.Measured[f][Tip]).Length * 1000:F1} mm off its measurement");
        }
    }

    [Theory]
    [InlineData(6)]
    [InlineData(8)]
    [InlineData(12)]
    public void Spike_InsideTheGate_OfAFastMarker_IsRejectedWhenBothGeometricJudgesSeeIt(int seed)
    {
        // The hand cluster's tip swinging 0.8 rad at 1.8 Hz (up to 2.5 m/s): its filter has learned accelerations that
        // widen its gate, and a 35 mm spike lies inside it. The partners' distances back the prediction against it,
        // and so does the placement from the markers that move rigidly with it: both, so it is rejected from its first
        // frame (it was let in, and acquitted back three frames later). (With seeds 4 and 9 of this scene one of the two
        // cannot tell, and the spike still gets in.)
        const double size = 0.035;
        var scene = new Forearm(seed, swing: 0.8, hz: 1.8, hand: true);
        var spike = new Vec3(0, size, 0);
        var tip = Run(scene, RepairStages.WithDonorFill([], Forearm.Markers, Rate), spike, 200..203, Frames, out var events);
        var report = string.Join(" ", events.Where(e => e.Marker == Tip && e.FrameNumber >= 195 && e.FrameNumber < 210).Select(e => $"{e.Kind}@{e.FrameNumber}"));
        for (var f = 200; f < 203; f++)
        {
            Assert.True((tip[f] - scene.Truth[f][Tip]).Length < size / 2, $"frame {f}: tip {(tip[f] - scene.Truth[f][Tip]).Length * 1000:F0} mm off; {report}");
        }
    }

    [Theory]
    [InlineData(50.0)]
    [InlineData(120.0)]
    public void SpikeEnd_OnACurve_TheMarkerBackPassesThroughAtOnce(double rate)
    {
        // One marker round a 0.3 m circle at 1.5 m/s (7.5 m/s^2 the constant-velocity prediction does not follow), a
        // 100 mm spike for about 65 ms, with the filter alone: every spiked frame is replaced, and once the spike ends
        // the measurement passes through at once, though the prediction has drifted meanwhile.
        var session = new RepairSession(["M"], rate, RepairOptions.Default);
        var frame = session.CreateFrame(0);
        var rng = new Random(11);
        var spikeStart = (int)(2 * rate);
        var spikeFrames = (int)Math.Round(0.065 * rate);
        var events = new List<RepairEvent>();
        for (var f = 0; f < 4 * rate; f++)
        {
            var angle = 5.0 * f / rate;
            var truth = new Vec3(0.3 * Math.Cos(angle), 1.0, 0.3 * Math.Sin(angle)) + RandomGeometry.Gaussian(rng, 0.0003);
            var spiked = f >= spikeStart && f < spikeStart + spikeFrames;
            frame.FrameNumber = f;
            frame.TimestampSeconds = f / rate;
            frame.SetMeasured(0, spiked ? truth + new Vec3(0, 0.1, 0) : truth, float.NaN);
            session.Process(frame);
            events.AddRange(session.Events.ToArray());
            if (spiked)
            {
                Assert.NotEqual(SampleProvenance.Measured, frame.Provenance[0]);
            }
            else
            {
                Assert.True(frame.Positions[0] == truth, $"frame {f}: {frame.Provenance[0]}, {(frame.Positions[0] - truth).Length * 1000:F1} mm off");
            }
        }
        Assert.Contains(events, e => e.Kind == RepairEventKind.Jump && e.FrameNumber == spikeStart);
        Assert.DoesNotContain(events, e => e.Kind is RepairEventKind.Reacquired or RepairEventKind.StepAccepted);
    }
}
