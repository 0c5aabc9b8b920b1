using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Core.Takes;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Synthesis;

public sealed class SyntheticCaptureTests
{
    private static readonly Lazy<SynthResult> Default = new(() => SyntheticCapture.Generate(new SynthOptions()));

    private readonly ITestOutputHelper _output;

    public SyntheticCaptureTests(ITestOutputHelper output) => _output = output;

    private static SynthResult Short(int seed = 1, double noise = 0.5, double tissue = 1.0, bool corrupt = true) =>
        SyntheticCapture.Generate(new SynthOptions { Seconds = 10, Seed = seed, NoiseMm = noise, SoftTissueMm = tissue, Corrupt = corrupt });

    [Fact]
    public void Generate_SameSeed_GivesIdenticalTakesAndEvents()
    {
        var a = Short(seed: 7);
        var b = Short(seed: 7);
        Assert.Equal(a.Truth.Positions, b.Truth.Positions);
        Assert.Equal(a.Corrupted.Positions, b.Corrupted.Positions);
        Assert.Equal(a.Events.Count, b.Events.Count);
        for (var i = 0; i < a.Events.Count; i++)
        {
            Assert.Equal(a.Events[i].Kind, b.Events[i].Kind);
            Assert.Equal(a.Events[i].StartFrame, b.Events[i].StartFrame);
            Assert.Equal(a.Events[i].Markers, b.Events[i].Markers);
        }
    }

    [Fact]
    public void Generate_DifferentSeed_GivesDifferentMotion()
    {
        var a = Short(seed: 1, noise: 0);
        var b = Short(seed: 2, noise: 0);
        var sum = 0.0;
        for (var i = 0; i < a.Truth.Positions.Length; i++)
        {
            sum += Vec3.Distance(a.Truth.Positions[i], b.Truth.Positions[i]);
        }
        Assert.True(sum / a.Truth.Positions.Length > 0.05, "mean distance between two seeds' markers should be many centimetres");
    }

    [Fact]
    public void Take_IsYUpMetresWithMillimetreSource_AndFrameCountFromDuration()
    {
        var r = SyntheticCapture.Generate(new SynthOptions { Seconds = 21.84, RateHz = 50 });
        Assert.Equal(1092, r.Truth.FrameCount);
        Assert.Equal(50, r.Truth.FrameRateHz);
        Assert.Equal(0, r.Truth.FirstFrame);
        Assert.Equal(UpAxis.Y, r.Truth.UpAxis);
        Assert.Equal(LengthUnit.Millimetres, r.Truth.SourceUnit);
        Assert.Equal(UpAxis.Y, r.Corrupted.UpAxis);
        Assert.Equal(LengthUnit.Millimetres, r.Corrupted.SourceUnit);
        Assert.Equal(r.Figure.MarkerNames, r.Truth.MarkerNames);
        Assert.StartsWith("Skeleton:", r.Truth.MarkerNames[0], StringComparison.Ordinal);
        foreach (var p in r.Truth.Positions)
        {
            Assert.True(p.IsValid);
        }
    }

    [Fact]
    public void Figure_Has13SegmentsOf3To4NonCollinearMarkers_And37To45Markers()
    {
        var figure = SyntheticCapture.DescribeFigure();
        Assert.InRange(figure.SegmentCount, 13, 15);
        Assert.InRange(figure.MarkerNames.Count, 37, 45);
        Assert.Equal(41, figure.MarkerNames.Count);
        Assert.Equal(figure.MarkerNames.Count, figure.MarkerNames.Distinct().Count());
        var total = 0;
        for (var s = 0; s < figure.SegmentCount; s++)
        {
            var group = figure.MarkerGroups[s];
            Assert.InRange(group.Count, 3, 4);
            total += group.Count;
            var bestArea = 0.0;
            foreach (var a in group)
            {
                foreach (var b in group)
                {
                    foreach (var c in group)
                    {
                        var o = figure.MarkerOffsetsMetres;
                        bestArea = Math.Max(bestArea, Vec3.Cross(o[b] - o[a], o[c] - o[a]).Length / 2);
                    }
                }
            }
            Assert.True(bestArea > 0.001, $"{figure.SegmentNames[s]}: largest marker triangle {bestArea * 1e4:0.0} cm^2 (collinear?)");
            foreach (var m in group)
            {
                Assert.Equal(s, figure.MarkerSegments[m]);
            }
        }
        Assert.Equal(figure.MarkerNames.Count, total);
        foreach (var name in new[] { "WaistLFront", "HeadTop", "LShoulderTop", "LElbowOut", "LWristIn", "LKneeOut", "LAnkleOut", "LToeOut", "RToeIn", "BackTop" })
        {
            Assert.Contains("Skeleton:" + name, figure.MarkerNames);
        }
    }

    [Fact]
    public void Figure_TreeIsRootedAtPelvis_WithAdultBoneLengths()
    {
        var figure = SyntheticCapture.DescribeFigure();
        Assert.Equal(-1, figure.SegmentParents[0]);
        Assert.Equal("Pelvis", figure.SegmentNames[0]);
        for (var s = 1; s < figure.SegmentCount; s++)
        {
            Assert.InRange(figure.SegmentParents[s], 0, s - 1);
        }
        double Bone(string name) => figure.JointOffsetsMetres[figure.SegmentIndexOf(name)].Length;
        Assert.Equal(0.43, Bone("LShank"), 3); // thigh: hip to knee
        Assert.Equal(0.42, Bone("RFoot"), 3); // shank: knee to ankle
        Assert.Equal(0.30, Bone("LForearm"), 3); // upper arm: shoulder to elbow
        Assert.Equal(figure.SegmentIndexOf("LThigh"), figure.SegmentParents[figure.SegmentIndexOf("LShank")]);
        Assert.Equal(figure.SegmentIndexOf("Thorax"), figure.SegmentParents[figure.SegmentIndexOf("Head")]);
    }

    [Fact]
    public void Noise_IsAboutHalfAMillimetrePerCoordinate()
    {
        var noisy = Short(noise: 0.5, corrupt: false).Truth.Positions;
        var clean = Short(noise: 0.0, corrupt: false).Truth.Positions;
        Span<double> sum = stackalloc double[3];
        Span<double> sumSq = stackalloc double[3];
        for (var i = 0; i < noisy.Length; i++)
        {
            var d = (noisy[i] - clean[i]) * 1000.0;
            for (var axis = 0; axis < 3; axis++)
            {
                sum[axis] += d[axis];
                sumSq[axis] += d[axis] * d[axis];
            }
        }
        for (var axis = 0; axis < 3; axis++)
        {
            var mean = sum[axis] / noisy.Length;
            var sd = Math.Sqrt(sumSq[axis] / noisy.Length - mean * mean);
            _output.WriteLine($"axis {axis}: mean {mean:0.0000} mm, sd {sd:0.0000} mm");
            Assert.InRange(sd, 0.49, 0.51);
            Assert.InRange(mean, -0.01, 0.01);
        }
    }

    [Fact]
    public void WithoutNoiseAndWobble_SegmentsAreExactlyRigid_AndPosesReproduceMarkers()
    {
        var r = Short(noise: 0, tissue: 0, corrupt: false);
        var take = r.Truth;
        foreach (var group in r.Figure.MarkerGroups)
        {
            foreach (var a in group)
            {
                foreach (var b in group)
                {
                    var d0 = Vec3.Distance(take.Get(0, a), take.Get(0, b));
                    for (var f = 0; f < take.FrameCount; f += 7)
                    {
                        Assert.Equal(d0, Vec3.Distance(take.Get(f, a), take.Get(f, b)), 9);
                    }
                }
            }
        }
        for (var f = 0; f < take.FrameCount; f += 13)
        {
            for (var m = 0; m < take.MarkerCount; m++)
            {
                Assert.True(Vec3.Distance(r.Figure.RigidMarkerPosition(f, m), take.Get(f, m)) < 1e-12);
            }
            for (var s = 1; s < r.Figure.SegmentCount; s++)
            {
                var bone = Vec3.Distance(r.Figure.JointPosition(f, s), r.Figure.JointPosition(f, r.Figure.SegmentParents[s]));
                Assert.Equal(r.Figure.JointOffsetsMetres[s].Length, bone, 9);
            }
        }
    }

    [Fact]
    public void DistanceWithinSegments_StaysConstantWithinNoise_AcrossAdjacentSegments_Varies()
    {
        var r = Default.Value;
        var figure = r.Figure;
        var std = DistanceStdMm(r.Truth);
        var n = r.Truth.MarkerCount;
        var worstWithin = 0.0;
        for (var a = 0; a < n; a++)
        {
            for (var b = a + 1; b < n; b++)
            {
                if (figure.MarkerSegments[a] == figure.MarkerSegments[b])
                {
                    worstWithin = Math.Max(worstWithin, std[a, b]);
                }
            }
        }
        _output.WriteLine($"largest within-segment distance SD: {worstWithin:0.00} mm");
        Assert.True(worstWithin < 2.5, $"within-segment distance SD up to {worstWithin:0.00} mm; noise 0.5 mm and 1 mm wobble allow about 1.5");
        for (var s = 1; s < figure.SegmentCount; s++)
        {
            var parent = figure.SegmentParents[s];
            var largest = 0.0;
            var smallest = double.MaxValue;
            foreach (var a in figure.MarkerGroups[s])
            {
                foreach (var b in figure.MarkerGroups[parent])
                {
                    largest = Math.Max(largest, std[a, b]);
                    smallest = Math.Min(smallest, std[a, b]);
                }
            }
            _output.WriteLine($"{figure.SegmentNames[s]} vs {figure.SegmentNames[parent]}: SD {smallest:0.0} to {largest:0.0} mm");
            Assert.True(largest > 10, $"{figure.SegmentNames[s]} vs {figure.SegmentNames[parent]}: distances barely vary ({largest:0.0} mm)");
        }
    }

    [Fact]
    public void Motion_WalksTurnsAndReaches_WithinACaptureVolume()
    {
        var r = Default.Value;
        var f = r.Figure;
        var frames = r.Truth.FrameCount;
        var path = 0.0;
        var maxRadius = 0.0;
        var headingMin = double.MaxValue;
        var headingMax = double.MinValue;
        var unwrapped = 0.0;
        var previousHeading = double.NaN;
        var handAboveShoulder = 0;
        var minToe = double.MaxValue;
        var maxHead = 0.0;
        var top = r.Truth.IndexOf("Skeleton:HeadTop");
        var wrists = new[] { r.Truth.IndexOf("Skeleton:LWristOut"), r.Truth.IndexOf("Skeleton:RWristOut") };
        var shoulders = new[] { r.Truth.IndexOf("Skeleton:LShoulderTop"), r.Truth.IndexOf("Skeleton:RShoulderTop") };
        var toe = r.Truth.IndexOf("Skeleton:LToeOut");
        for (var i = 0; i < frames; i++)
        {
            var p = f.JointPosition(i, 0);
            if (i > 0)
            {
                var q = f.JointPosition(i - 1, 0);
                path += Math.Sqrt((p.X - q.X) * (p.X - q.X) + (p.Z - q.Z) * (p.Z - q.Z));
            }
            maxRadius = Math.Max(maxRadius, Math.Sqrt(p.X * p.X + p.Z * p.Z));
            var forward = f.SegmentRotation(i, 0).Rotate(new Vec3(1, 0, 0));
            var heading = Math.Atan2(-forward.Z, forward.X);
            if (!double.IsNaN(previousHeading))
            {
                unwrapped += Math.IEEERemainder(heading - previousHeading, 2 * Math.PI);
            }
            previousHeading = heading;
            headingMin = Math.Min(headingMin, unwrapped);
            headingMax = Math.Max(headingMax, unwrapped);
            for (var side = 0; side < 2; side++)
            {
                if (r.Truth.Get(i, wrists[side]).Y > r.Truth.Get(i, shoulders[side]).Y)
                {
                    handAboveShoulder++;
                }
            }
            minToe = Math.Min(minToe, r.Truth.Get(i, toe).Y);
            maxHead = Math.Max(maxHead, r.Truth.Get(i, top).Y);
        }
        _output.WriteLine($"path {path:0.0} m, max radius {maxRadius:0.0} m, heading range {(headingMax - headingMin) * 180 / Math.PI:0} deg, hand above shoulder {handAboveShoulder} frames, lowest toe {minToe:0.000} m, highest head {maxHead:0.000} m");
        Assert.InRange(path, 15, 75);
        Assert.True(maxRadius < 6.5, $"wandered {maxRadius:0.0} m from the origin");
        Assert.True(headingMax - headingMin > Math.PI, "the subject should turn by more than 180 degrees in a minute");
        Assert.True(handAboveShoulder > 0, "no reach brings the hand up to the shoulder");
        Assert.InRange(minToe, 0.005, 0.03);
        Assert.InRange(maxHead, 1.6, 1.9);
    }

    [Fact]
    public void Motion_IsTwiceContinuouslyDifferentiable()
    {
        // For a C2 trajectory the change of acceleration from one frame to the next is jerk * dt: it halves
        // when the rate doubles. A kink in velocity or a step in acceleration would not shrink.
        var (accel120, step120, where120) = AccelerationStats(120);
        var (accel240, step240, where240) = AccelerationStats(240);
        _output.WriteLine($"120 Hz: max acceleration {accel120:0.0} m/s^2, max change per frame {step120:0.00} m/s^2 ({where120})");
        _output.WriteLine($"240 Hz: max acceleration {accel240:0.0} m/s^2, max change per frame {step240:0.00} m/s^2 ({where240})");
        Assert.True(accel120 < 80, $"acceleration up to {accel120:0.0} m/s^2");
        Assert.InRange(step240 / step120, 0.35, 0.65);
    }

    private static (double MaxAcceleration, double MaxStep, string Where) AccelerationStats(double rate)
    {
        var take = SyntheticCapture.Generate(new SynthOptions { Seconds = 30, RateHz = rate, NoiseMm = 0, SoftTissueMm = 0, Corrupt = false }).Truth;
        var dt = 1 / rate;
        var maxAcceleration = 0.0;
        var maxStep = 0.0;
        var where = "";
        for (var m = 0; m < take.MarkerCount; m++)
        {
            for (var i = 2; i < take.FrameCount - 1; i++)
            {
                var a0 = (take.Get(i, m) - 2.0 * take.Get(i - 1, m) + take.Get(i - 2, m)) / (dt * dt);
                var a1 = (take.Get(i + 1, m) - 2.0 * take.Get(i, m) + take.Get(i - 1, m)) / (dt * dt);
                maxAcceleration = Math.Max(maxAcceleration, a1.Length);
                if ((a1 - a0).Length > maxStep)
                {
                    maxStep = (a1 - a0).Length;
                    where = $"{take.MarkerNames[m]} at {i * dt:0.00} s";
                }
            }
        }
        return (maxAcceleration, maxStep, where);
    }

    [Fact]
    public void Corruption_EventsAreRecorded_AndExplainEveryChangedSample()
    {
        var r = Default.Value;
        var truth = r.Truth;
        var corrupted = r.Corrupted;
        Assert.Equal(truth.MarkerCount, corrupted.MarkerCount);
        var covered = new bool[truth.Positions.Length];
        foreach (var e in r.Events)
        {
            foreach (var m in e.Markers)
            {
                for (var f = e.StartFrame; f < e.EndFrame; f++)
                {
                    Assert.False(covered[f * truth.MarkerCount + m], "two events overlap on one sample");
                    covered[f * truth.MarkerCount + m] = true;
                }
            }
        }
        for (var i = 0; i < covered.Length; i++)
        {
            var same = corrupted.Positions[i].Equals(truth.Positions[i]);
            Assert.True(same != covered[i], $"sample {i}: changed={!same}, covered by an event={covered[i]}");
        }
        foreach (var kind in Enum.GetValues<CorruptionKind>())
        {
            if (kind != CorruptionKind.UnlabeledReturn)
            {
                Assert.Contains(r.Events, e => e.Kind == kind);
            }
        }
        for (var i = 1; i < r.Events.Count; i++)
        {
            Assert.True(r.Events[i - 1].StartFrame <= r.Events[i].StartFrame);
        }
    }

    [Fact]
    public void Corruption_KindsHaveTheirSpecifiedShapes()
    {
        var r = Default.Value;
        var rate = r.Truth.FrameRateHz;
        foreach (var e in r.Events)
        {
            Assert.True(e.StartFrame >= rate * 1.0, "no corruption in the first second");
            Assert.True(e.EndFrame < r.Truth.FrameCount);
            switch (e.Kind)
            {
                case CorruptionKind.Occlusion:
                    Assert.Single(e.Markers);
                    Assert.InRange(e.FrameCount / rate, 0.05 - 1e-9, 2.0 + 1e-9);
                    for (var f = e.StartFrame; f < e.EndFrame; f++)
                    {
                        Assert.False(r.Corrupted.IsPresent(f, e.Markers[0]));
                    }
                    break;
                case CorruptionKind.SegmentOcclusion:
                    Assert.Equal(r.Figure.MarkerGroups[e.Segment], e.Markers);
                    Assert.InRange(e.FrameCount / rate, 0.05 - 1e-9, 2.0 + 1e-9);
                    foreach (var m in e.Markers)
                    {
                        Assert.False(r.Corrupted.IsPresent(e.StartFrame, m));
                        Assert.False(r.Corrupted.IsPresent(e.EndFrame - 1, m));
                    }
                    break;
                case CorruptionKind.Spike:
                    Assert.InRange(e.FrameCount, 1, 10);
                    Assert.InRange(e.DisplacementMetres.Length * 1000, 30, 150);
                    Assert.Equal(e.DisplacementMetres.Length,
                        Vec3.Distance(r.Corrupted.Get(e.StartFrame, e.Markers[0]), r.Truth.Get(e.StartFrame, e.Markers[0])), 9);
                    break;
                case CorruptionKind.Swap:
                    Assert.Equal(2, e.Markers.Count);
                    Assert.True(Vec3.Distance(r.Truth.Get(e.StartFrame, e.Markers[0]), r.Truth.Get(e.StartFrame, e.Markers[1])) < 0.15);
                    Assert.Equal(r.Truth.Get(e.StartFrame, e.Markers[1]), r.Corrupted.Get(e.StartFrame, e.Markers[0]));
                    Assert.Equal(r.Truth.Get(e.EndFrame - 1, e.Markers[0]), r.Corrupted.Get(e.EndFrame - 1, e.Markers[1]));
                    break;
                default:
                    Assert.Fail($"unexpected event kind {e.Kind}");
                    break;
            }
        }
    }

    [Fact]
    public void Corruption_AtDefaultRates_HasTheExpectedCounts()
    {
        var r = Default.Value;
        int Count(CorruptionKind k) => r.Events.Count(e => e.Kind == k);
        _output.WriteLine($"occlusions {Count(CorruptionKind.Occlusion)}, segment {Count(CorruptionKind.SegmentOcclusion)}, spikes {Count(CorruptionKind.Spike)}, swaps {Count(CorruptionKind.Swap)}");
        Assert.InRange(Count(CorruptionKind.Occlusion), 27, 30);
        Assert.InRange(Count(CorruptionKind.SegmentOcclusion), 3, 4);
        Assert.InRange(Count(CorruptionKind.Spike), 10, 12);
        Assert.InRange(Count(CorruptionKind.Swap), 2, 3);
    }

    [Fact]
    public void WithoutCorruption_CorruptedIsTheTruth()
    {
        var r = Short(corrupt: false);
        Assert.Same(r.Truth, r.Corrupted);
        Assert.Empty(r.Events);
    }

    [Fact]
    public void UnlabeledReturns_AddColumnsCarryingTheHiddenMarker()
    {
        var r = SyntheticCapture.Generate(new SynthOptions { Seconds = 30, UnlabeledReturnsPerMinute = 6 });
        var returns = r.Events.Where(e => e.Kind == CorruptionKind.UnlabeledReturn).ToList();
        Assert.Equal(3, returns.Count);
        Assert.Equal(r.Truth.MarkerCount + returns.Count, r.Corrupted.MarkerCount);
        foreach (var e in returns)
        {
            Assert.StartsWith("Unlabeled ", r.Corrupted.MarkerNames[e.UnlabeledColumn], StringComparison.Ordinal);
            Assert.InRange(e.ReturnFrame, e.StartFrame + 1, e.EndFrame - 1);
            var m = e.Markers[0];
            for (var f = 0; f < r.Truth.FrameCount; f++)
            {
                var inEvent = f >= e.StartFrame && f < e.EndFrame;
                Assert.Equal(!inEvent, r.Corrupted.IsPresent(f, m));
                var carried = f >= e.ReturnFrame && f < e.EndFrame;
                Assert.Equal(carried, r.Corrupted.IsPresent(f, e.UnlabeledColumn));
                if (carried)
                {
                    Assert.Equal(r.Truth.Get(f, m), r.Corrupted.Get(f, e.UnlabeledColumn));
                }
            }
        }
    }

    [Fact]
    public void Generate_RejectsBadOptions_NamingTheOption()
    {
        var e = Assert.Throws<ArgumentOutOfRangeException>(() => SyntheticCapture.Generate(new SynthOptions { Seconds = 0 }));
        Assert.Contains("Seconds", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentOutOfRangeException>(() => SyntheticCapture.Generate(new SynthOptions { MinSpikeMm = 50, MaxSpikeMm = 40 }));
        Assert.Contains("MaxSpikeMm", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentOutOfRangeException>(() => SyntheticCapture.Generate(new SynthOptions { NoiseMm = -1 }));
        Assert.Contains("NoiseMm", e.Message, StringComparison.Ordinal);
    }

    internal static double[,] DistanceStdMm(Take take)
    {
        var n = take.MarkerCount;
        var sum = new double[n, n];
        var sumSq = new double[n, n];
        for (var f = 0; f < take.FrameCount; f++)
        {
            for (var a = 0; a < n; a++)
            {
                for (var b = a + 1; b < n; b++)
                {
                    var d = Vec3.Distance(take.Get(f, a), take.Get(f, b)) * 1000;
                    sum[a, b] += d;
                    sumSq[a, b] += d * d;
                }
            }
        }
        var std = new double[n, n];
        for (var a = 0; a < n; a++)
        {
            for (var b = a + 1; b < n; b++)
            {
                var mean = sum[a, b] / take.FrameCount;
                std[a, b] = std[b, a] = Math.Sqrt(Math.Max(0, sumSq[a, b] / take.FrameCount - mean * mean));
            }
        }
        return std;
    }
}
