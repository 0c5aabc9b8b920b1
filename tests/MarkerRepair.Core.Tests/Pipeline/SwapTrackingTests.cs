using System.Globalization;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Rigid;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>
/// Swaps that last, in fast motion (a hand swung at up to 7 m/s, sampled at 50 Hz): with the donor fill's pair
/// statistics beside the filter, the session follows a swap for its whole length and ends it where the source
/// does; the geometry judge tells the source's labels from the exchanged ones and cannot tell a symmetric group's.
/// </summary>
public sealed class SwapTrackingTests(ITestOutputHelper output)
{
    private const double Rate = 50;
    private const int Frames = 600;

    /// <summary>A rigid "hand" of four markers 60 to 110 mm apart (0..3) swung round a circle of 0.45 m radius at 0.7 to
    /// 7.4 m/s while it turns, and four slow markers of a "trunk" (4..7). Metres; measured = truth plus 0.3 mm noise.</summary>
    private sealed class FastHand
    {
        public const int Markers = 8;

        private static readonly Vec3[] HandOffsets =
        [
            new(0, 0, 0), new(0.10, 0, 0), new(0.03, 0.08, 0), new(0.05, 0.02, 0.07),
        ];

        public FastHand(int seed, Vec3[]? handOffsets = null)
        {
            var offsets = handOffsets ?? HandOffsets;
            var rng = new Random(seed);
            Truth = new Vec3[Frames][];
            Measured = new Vec3[Frames][];
            for (var f = 0; f < Frames; f++)
            {
                var t = f / Rate;
                var angle = (9 * t) + (3 * Math.Sin(2.5 * t));
                var centre = new Vec3(0.45 * Math.Cos(angle), 1.2 + (0.1 * Math.Sin(3 * t)), 0.45 * Math.Sin(angle));
                var rotation = (Quat.FromAxisAngle(new Vec3(0, 1, 0), -angle)
                    * Quat.FromAxisAngle(new Vec3(1, 0, 0), 0.5 * Math.Sin(4 * t))).Normalized();
                var pose = new RigidTransform(rotation, centre);
                var truth = new Vec3[Markers];
                for (var m = 0; m < 4; m++)
                {
                    truth[m] = pose.Apply(offsets[m]);
                }
                for (var k = 0; k < 4; k++)
                {
                    truth[4 + k] = new Vec3(0.2 * Math.Cos(k * 1.6), 0.9 + (0.15 * k), 0.2 * Math.Sin(k * 1.6))
                        + new Vec3(0.03 * Math.Sin((1.1 + k) * t), 0.02 * Math.Sin(0.7 * t), 0.03 * Math.Cos((0.9 + k) * t));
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

        public static string[] Names() => ["H0", "H1", "H2", "H3", "T4", "T5", "T6", "T7"];

        public double Speed(int f, int m) => (Truth[f][m] - Truth[f - 1][m]).Length * Rate;

        /// <summary>Loads frame <paramref name="f"/>, markers <paramref name="a"/> and <paramref name="b"/> exchanged when
        /// <paramref name="swapped"/> says so (as a labeller that mixed them up).</summary>
        public void Load(MarkerFrame frame, int f, int a, int b, bool swapped) =>
            Load(frame, f, (_, m) => !swapped ? m : m == a ? b : m == b ? a : m);

        /// <summary>Loads frame <paramref name="f"/> with slot m carrying marker <paramref name="sourceOf"/>(f, m)'s
        /// measurement, changed by <paramref name="edit"/> (Missing hides the slot).</summary>
        public void Load(MarkerFrame frame, int f, Func<int, int, int> sourceOf, Func<int, int, Vec3, Vec3>? edit = null)
        {
            frame.FrameNumber = f;
            frame.TimestampSeconds = f / Rate;
            for (var m = 0; m < Markers; m++)
            {
                var p = Measured[f][sourceOf(f, m)];
                p = edit is null ? p : edit(f, m, p);
                if (p.IsValid)
                {
                    frame.SetMeasured(m, p, float.NaN);
                }
                else
                {
                    frame.SetMissing(m);
                }
            }
        }
    }

    private const int SwapA = 1;
    private const int SwapB = 2;
    private const int SwapStart = 300;
    private const int SwapFrames = 80;

    private static bool Swapped(int f) => f >= SwapStart && f < SwapStart + SwapFrames;

    /// <summary>Runs a session over the fast hand with markers <see cref="SwapA"/> and <see cref="SwapB"/> exchanged over
    /// the swap's frames; per frame the largest distance of the two markers' outputs from their truth, metres.</summary>
    private static double[] Run(FastHand scene, IReadOnlyList<IFrameStage> stages, out List<RepairEvent> events) =>
        Run(scene, stages, (f, m) => !Swapped(f) ? m : m == SwapA ? SwapB : m == SwapB ? SwapA : m, null, [SwapA, SwapB], out events);

    /// <summary>As above with any source labelling and edits; per frame the largest error over <paramref name="watched"/>
    /// (markers hidden or edited in that frame left out).</summary>
    private static double[] Run(FastHand scene, IReadOnlyList<IFrameStage> stages, Func<int, int, int> sourceOf,
        Func<int, int, Vec3, Vec3>? edit, int[] watched, out List<RepairEvent> events)
    {
        var session = new RepairSession(FastHand.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        var errors = new double[Frames];
        events = [];
        for (var f = 0; f < Frames; f++)
        {
            scene.Load(frame, f, sourceOf, edit);
            session.Process(frame);
            foreach (var m in watched)
            {
                if (edit is not null && edit(f, m, Vec3.Zero) != Vec3.Zero)
                {
                    continue;
                }
                errors[f] = Math.Max(errors[f], (frame.Positions[m] - scene.Truth[f][m]).Length);
            }
            events.AddRange(session.Events.ToArray());
        }
        return errors;
    }

    private static int WrongFrames(double[] errors, int from, int to)
    {
        var wrong = 0;
        for (var f = from; f < to; f++)
        {
            wrong += errors[f] > 0.005 ? 1 : 0;
        }
        return wrong;
    }

    private static int SwappedSource(int f, int m) => !Swapped(f) ? m : m == SwapA ? SwapB : m == SwapB ? SwapA : m;

    [Fact]
    public void LastingSwap_WithOneSlotMissingForThreeFrames_KeepsTheLabels()
    {
        var scene = new FastHand(3);
        // The slot labelled A (carrying B's marker) is not seen at frames 340 to 342.
        Vec3 Edit(int f, int m, Vec3 p) => m == SwapA && f >= 340 && f <= 342 ? Vec3.Missing : p;
        var errors = Run(scene, RepairStages.WithDonorFill([], FastHand.Markers, Rate), SwappedSource, Edit, [SwapA, SwapB], out var events);
        Assert.Equal(0, WrongFrames(errors, 343, SwapStart + SwapFrames + 100));
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapEnd && e.FrameNumber == SwapStart + SwapFrames && e.Marker == SwapA);
    }

    [Fact]
    public void LastingSwap_AGlitchOrAMergeOnOneSlot_IsNotHandedToThePartner()
    {
        var scene = new FastHand(3);
        // A 350 mm glitch on the slot labelled A at frame 340, and the slot labelled A on the other slot's point at
        // frames 350 to 355 (a merge).
        Vec3 Edit(int f, int m, Vec3 p) => m == SwapA && f == 340 ? p + new Vec3(0.25, 0.25, 0)
            : m == SwapA && f >= 350 && f <= 355 ? scene.Measured[f][SwappedSource(f, SwapB)] : p;
        var stages = RepairStages.WithDonorFill([], FastHand.Markers, Rate);
        var session = new RepairSession(FastHand.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        var events = new List<RepairEvent>();
        var wrong = 0;
        for (var f = 0; f < Frames; f++)
        {
            scene.Load(frame, f, SwappedSource, Edit);
            session.Process(frame);
            events.AddRange(session.Events.ToArray());
            if (f < SwapStart)
            {
                continue;
            }
            // The marker whose measurement sits in the slot labelled A (B, during the swap) never gets the glitch or the
            // merged point as a measurement.
            var errorB = (frame.Positions[SwapB] - scene.Truth[f][SwapB]).Length;
            var heldOff = frame.Provenance[SwapB] is not (SampleProvenance.Measured or SampleProvenance.Corrected) || frame.SdMetres[SwapB] > 0.002;
            Assert.True(errorB < 0.02 || heldOff, string.Create(CultureInfo.InvariantCulture, $"frame {f}: marker B {errorB * 1000:F0} mm off as {frame.Provenance[SwapB]}"));
            if (f > 356 && f < SwapStart + SwapFrames + 100)
            {
                wrong += Math.Max((frame.Positions[SwapA] - scene.Truth[f][SwapA]).Length, errorB) > 0.005 ? 1 : 0;
            }
        }
        Assert.Equal(0, wrong);
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapEnd && e.FrameNumber == SwapStart + SwapFrames && e.Marker == SwapA);
    }

    [Theory]
    [InlineData(3)]
    [InlineData(11)]
    public void BackFromABridgedGapInFastMotion_TheMeasurementsPassThroughUnchanged(int seed)
    {
        // A hand marker hidden for 12 frames while the hand swings at up to 7 m/s: the donor fill bridges the gap, and
        // the filter restarts on the fill's velocity, which lags the hand. The marker's measurements after the gap are
        // the marker: none of them is judged by that velocity and replaced.
        var scene = new FastHand(seed);
        var session = new RepairSession(FastHand.Names(), Rate, RepairOptions.Default, RepairStages.WithDonorFill([], FastHand.Markers, Rate));
        var frame = session.CreateFrame(0);
        var changed = new List<int>();
        for (var f = 0; f < Frames; f++)
        {
            scene.Load(frame, f, (_, m) => m, (g, m, p) => m == 0 && g % 100 >= 50 && g % 100 < 62 && g >= 200 ? Vec3.Missing : p);
            session.Process(frame);
            if (f >= 200 && f % 100 >= 62 && frame.Positions[0] != scene.Measured[f][0])
            {
                changed.Add(f);
            }
        }
        Assert.True(changed.Count == 0, "changed after the gaps at frames " + string.Join(",", changed));
    }

    [Fact]
    public void TwoSwapsInOneRigidGroup_AtOnce_AreBothUndone()
    {
        var scene = new FastHand(3);
        int Source(int f, int m) => !Swapped(f) ? m : m switch { 0 => 3, 3 => 0, 1 => 2, 2 => 1, _ => m };
        int[] hand = [0, 1, 2, 3];
        var withGeometry = Run(scene, RepairStages.WithDonorFill([], FastHand.Markers, Rate), Source, null, hand, out var events);
        var filterAlone = Run(scene, [], Source, null, hand, out _);
        var wrong = WrongFrames(withGeometry, SwapStart, SwapStart + SwapFrames + 100);
        var wrongAlone = WrongFrames(filterAlone, SwapStart, SwapStart + SwapFrames + 100);
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"wrong frames: {wrong} with the geometry, {wrongAlone} with the filter alone"));
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapStart && e.FrameNumber == SwapStart && e.Marker == 0 && e.OtherMarker == 3);
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapStart && e.FrameNumber == SwapStart && e.Marker == 1 && e.OtherMarker == 2);
        Assert.True(wrong <= wrongAlone, string.Create(CultureInfo.InvariantCulture, $"{wrong} wrong frames with the geometry, {wrongAlone} alone"));
        Assert.Equal(0, wrong);
    }

    [Fact]
    public void LastingSwap_InFastMotion_IsUndoneForItsWholeLength_AndEndsWithTheSource()
    {
        var scene = new FastHand(3);
        var fastest = 0.0;
        for (var f = SwapStart; f < SwapStart + SwapFrames; f++)
        {
            fastest = Math.Max(fastest, scene.Speed(f, SwapA));
        }
        // The premise: in the swap the hand moves further in a frame than the swap displaces a marker.
        var separation = (scene.Truth[SwapStart][SwapA] - scene.Truth[SwapStart][SwapB]).Length;
        Assert.True(fastest / Rate > separation, string.Create(CultureInfo.InvariantCulture, $"fastest {fastest:F1} m/s, separation {separation * 1000:F0} mm"));

        var errors = Run(scene, RepairStages.WithDonorFill([], FastHand.Markers, Rate), out var events);
        var wrong = 0;
        for (var f = SwapStart; f < SwapStart + SwapFrames + 100; f++)
        {
            wrong += errors[f] > 0.005 ? 1 : 0;
        }
        var filterAlone = Run(scene, [], out _);
        var filterWrong = 0;
        for (var f = SwapStart; f < SwapStart + SwapFrames + 100; f++)
        {
            filterWrong += filterAlone[f] > 0.005 ? 1 : 0;
        }
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"wrong frames in and after the swap: {wrong} with the geometry, {filterWrong} with the filter alone"));
        Assert.True(filterWrong > 0, "the premise: the paper's frame-by-frame detector alone loses this swap");
        Assert.Equal(0, wrong);
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapStart && e.FrameNumber == SwapStart && e.Marker == SwapA && e.OtherMarker == SwapB);
        Assert.Contains(events, e => e.Kind == RepairEventKind.SwapEnd && e.FrameNumber == SwapStart + SwapFrames && e.Marker == SwapA && e.Frames == SwapFrames);
        Assert.DoesNotContain(events, e => e.Kind == RepairEventKind.SwapStart && e.FrameNumber != SwapStart);
    }

    /// <summary>Feeds <paramref name="frames"/> clean frames of the scene through a donor fill stage, returns it.</summary>
    private static DonorFillStage Learned(FastHand scene, int frames)
    {
        var stages = RepairStages.WithDonorFill([], FastHand.Markers, Rate);
        var session = new RepairSession(FastHand.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        for (var f = 0; f < frames; f++)
        {
            scene.Load(frame, f, 0, 0, false);
            session.Process(frame);
        }
        return stages.OfType<DonorFillStage>().Single();
    }

    private static readonly bool[] NoDoubt = new bool[FastHand.Markers];

    private static readonly MeasurementStatus[] AllMeasured = Enumerable.Repeat(MeasurementStatus.Accepted, FastHand.Markers).ToArray();

    [Fact]
    public void Judge_BacksTheSourceLabels_WhenTheyFit_AndTheExchange_WhenTheSourceSwapped()
    {
        var scene = new FastHand(5);
        var judge = (ISwapGeometry)Learned(scene, 200);
        var f = 200;
        var raw = (Vec3[])scene.Measured[f].Clone();
        Assert.Equal(-1, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
        (raw[SwapA], raw[SwapB]) = (raw[SwapB], raw[SwapA]);
        Assert.Equal(1, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
        // A trunk marker and a hand marker: no steady partner in common, but each has its own steady partners.
        raw = (Vec3[])scene.Measured[f].Clone();
        Assert.Equal(-1, judge.Judge(0, 4, raw, AllMeasured, NoDoubt));
    }

    [Fact]
    public void Judge_TellsAMirrorImageByItsSide_ButNotAFlatSymmetricGroup()
    {
        // A regular tetrahedron of 100 mm edges: exchanging any two of its markers keeps every distance, but turns the
        // group into its mirror image, which the sign of its volume shows.
        var edge = 0.1;
        Vec3[] tetrahedron =
        [
            new(0, 0, 0), new(edge, 0, 0), new(edge / 2, edge * Math.Sqrt(3) / 2, 0),
            new(edge / 2, edge * Math.Sqrt(3) / 6, edge * Math.Sqrt(2.0 / 3.0)),
        ];
        var scene = new FastHand(7, tetrahedron);
        var judge = (ISwapGeometry)Learned(scene, 200);
        var raw = (Vec3[])scene.Measured[200].Clone();
        Assert.Equal(-1, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
        (raw[SwapA], raw[SwapB]) = (raw[SwapB], raw[SwapA]);
        Assert.Equal(1, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
        // A partner the side is judged by in doubt: no verdict.
        var doubt = new bool[FastHand.Markers];
        doubt[0] = true;
        Assert.Equal(0, judge.Judge(SwapA, SwapB, raw, AllMeasured, doubt));

        // A flat kite, markers 1 and 2 mirror images across the line through 0 and 3: the exchange keeps every distance
        // and the group's volume is nil, so nothing can tell.
        Vec3[] kite = [new(0, 0, 0), new(0.05, 0.06, 0), new(0.05, -0.06, 0), new(0.1, 0, 0)];
        var flat = new FastHand(8, kite);
        judge = (ISwapGeometry)Learned(flat, 200);
        raw = (Vec3[])flat.Measured[200].Clone();
        Assert.Equal(0, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
        (raw[SwapA], raw[SwapB]) = (raw[SwapB], raw[SwapA]);
        Assert.Equal(0, judge.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));
    }

    [Fact]
    public void Judge_NeedsStatistics_AndMeasuredPartners()
    {
        var scene = new FastHand(9);
        var fresh = (ISwapGeometry)Learned(scene, 1);
        var raw = (Vec3[])scene.Measured[1].Clone();
        (raw[SwapA], raw[SwapB]) = (raw[SwapB], raw[SwapA]);
        Assert.Equal(0, fresh.Judge(SwapA, SwapB, raw, AllMeasured, NoDoubt));

        var judge = (ISwapGeometry)Learned(scene, 200);
        raw = (Vec3[])scene.Measured[200].Clone();
        (raw[SwapA], raw[SwapB]) = (raw[SwapB], raw[SwapA]);
        var none = Enumerable.Repeat(MeasurementStatus.Missing, FastHand.Markers).ToArray();
        none[SwapA] = none[SwapB] = MeasurementStatus.Accepted;
        Assert.Equal(0, judge.Judge(SwapA, SwapB, raw, none, NoDoubt));
    }

    [Theory]
    [InlineData(nameof(RepairOptions.SwapKeepRatio), 0.99)]
    [InlineData(nameof(RepairOptions.SwapKeepRatio), double.PositiveInfinity)]
    [InlineData(nameof(RepairOptions.InGateSwapRatio), 0.5)]
    [InlineData(nameof(RepairOptions.InGateSwapRatio), double.NaN)]
    [InlineData(nameof(RepairOptions.SwapVetoFrames), 0)]
    public void SwapOptions_OutOfRange_AreRefusedByName(string name, double value)
    {
        var options = name switch
        {
            nameof(RepairOptions.SwapKeepRatio) => RepairOptions.Default with { SwapKeepRatio = value },
            nameof(RepairOptions.InGateSwapRatio) => RepairOptions.Default with { InGateSwapRatio = value },
            _ => RepairOptions.Default with { SwapVetoFrames = (int)value },
        };
        var error = Assert.ThrowsAny<ArgumentException>(options.Validate);
        Assert.Contains(name, error.Message, StringComparison.Ordinal);
    }
}
