using System.Globalization;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>
/// <see cref="DonorFillStage"/> on a rigid cluster of six markers that moves and turns, beside four markers that
/// move on their own: the cluster's hidden marker is carried by the other cluster markers, not by the
/// independent ones; the offered uncertainty follows its formula and grows with the gap; the calibration
/// fills; a spike is corrected; no allocation per frame; a reset forgets.
/// </summary>
public sealed class DonorFillStageTests(ITestOutputHelper output)
{
    private const double Rate = 120;

    /// <summary>A rigid cluster (markers 0..5) on a curved path, turning about two axes; four independent markers
    /// (6..9) each on its own path 0.3 to 0.6 m away. Positions in metres, per frame; measured = truth plus noise.</summary>
    internal sealed class Scene
    {
        public const int ClusterSize = 6;
        public const int Independent = 4;
        public const int Markers = ClusterSize + Independent;

        private static readonly Vec3[] Offsets =
        [
            new(0.08, 0, 0), new(-0.06, 0.05, 0.02), new(0.01, -0.07, 0.04),
            new(0.03, 0.04, -0.08), new(-0.05, -0.03, -0.05), new(0.0, 0.09, 0.06),
        ];

        public Scene(int frames, double noiseSdMetres, int seed, double motionScale = 1.0, double[]? noisePerMarker = null)
        {
            var rng = new Random(seed);
            Truth = new Vec3[frames][];
            Measured = new Vec3[frames][];
            var axis1 = new Vec3(0.3, 1, 0.2).Normalized();
            var axis2 = new Vec3(1, 0, 0);
            var bases = new Vec3[Independent];
            var amplitudes = new Vec3[Independent];
            var freqs = new double[Independent];
            for (var k = 0; k < Independent; k++)
            {
                bases[k] = new Vec3(0.4 * Math.Cos(k * 1.7), 1.0 + (0.2 * k) - 0.3, 0.4 * Math.Sin(k * 1.7));
                amplitudes[k] = new Vec3(0.1 + (0.05 * k), 0.15, 0.2 - (0.03 * k));
                freqs[k] = 0.6 + (0.23 * k);
            }
            for (var f = 0; f < frames; f++)
            {
                var t = f / Rate;
                var truth = new Vec3[Markers];
                var pose = ClusterPose(t, motionScale, axis1, axis2);
                for (var m = 0; m < ClusterSize; m++)
                {
                    truth[m] = pose.Apply(Offsets[m]);
                }
                for (var k = 0; k < Independent; k++)
                {
                    var w = 2 * Math.PI * freqs[k];
                    truth[ClusterSize + k] = bases[k] + new Vec3(
                        amplitudes[k].X * Math.Sin(w * t),
                        amplitudes[k].Y * Math.Sin((1.3 * w * t) + k),
                        amplitudes[k].Z * Math.Cos((0.7 * w * t) + (2 * k)));
                }
                Truth[f] = truth;
                var measured = new Vec3[Markers];
                for (var m = 0; m < Markers; m++)
                {
                    measured[m] = truth[m] + RandomGeometry.Gaussian(rng, noisePerMarker?[m] ?? noiseSdMetres);
                }
                Measured[f] = measured;
            }
        }

        public Vec3[][] Truth { get; }

        public Vec3[][] Measured { get; }

        public int Frames => Truth.Length;

        public static string[] Names()
        {
            var names = new string[Markers];
            for (var m = 0; m < Markers; m++)
            {
                names[m] = (m < ClusterSize ? "C" : "I") + m.ToString(CultureInfo.InvariantCulture);
            }
            return names;
        }

        private static RigidTransform ClusterPose(double t, double scale, Vec3 axis1, Vec3 axis2)
        {
            var centre = new Vec3(
                0.3 * scale * Math.Sin(2 * Math.PI * 0.4 * t),
                1.0 + (0.1 * scale * Math.Sin(2 * Math.PI * 0.7 * t)),
                0.25 * scale * Math.Sin((2 * Math.PI * 0.3 * t) + 1));
            var rotation = Quat.FromAxisAngle(axis1, 1.2 * scale * Math.Sin(2 * Math.PI * 0.35 * t))
                * Quat.FromAxisAngle(axis2, 0.4 * scale * Math.Sin(2 * Math.PI * 0.5 * t));
            return new RigidTransform(rotation.Normalized(), centre);
        }

        /// <summary>Loads frame <paramref name="f"/> into <paramref name="frame"/>, the markers <paramref name="hidden"/> says missing.</summary>
        public void Load(MarkerFrame frame, int f, Func<int, int, bool> hidden)
        {
            frame.FrameNumber = f;
            frame.TimestampSeconds = f / Rate;
            for (var m = 0; m < Markers; m++)
            {
                if (hidden(f, m))
                {
                    frame.SetMissing(m);
                }
                else
                {
                    frame.SetMeasured(m, Measured[f][m], float.NaN);
                }
            }
        }
    }

    private static readonly Lazy<Scene> Noisy = new(() => new Scene(900, 0.0005, 17));

    private const int GapMarker = 0;
    private const int GapStart = 480;
    private const int GapFrames = 120;

    private static bool InGap(int f, int m) => m == GapMarker && f >= GapStart && f < GapStart + GapFrames;

    private static DonorFillStage Donors(IReadOnlyList<IFrameStage> stages)
    {
        foreach (var s in stages)
        {
            if (s is DonorFillStage d)
            {
                return d;
            }
        }
        throw new InvalidOperationException("no donor stage");
    }

    [Fact]
    public void Gap_InRigidCluster_IsFilledFromTheCluster_FarBetterThanTheFilter()
    {
        var scene = Noisy.Value;
        var names = Scene.Names();
        var stages = RepairStages.WithDonorFill([], Scene.Markers, Rate);
        var donors = Donors(stages);
        var session = new RepairSession(names, Rate, RepairOptions.Default, stages);
        var filterOnly = new RepairSession(names, Rate, RepairOptions.Default);
        var frame = session.CreateFrame(0);
        var plain = filterOnly.CreateFrame(0);
        double fillSquares = 0, filterSquares = 0, worst = 0;
        var rigidFrames = 0;
        var ranked = false;
        for (var f = 0; f < GapStart + GapFrames + 60; f++)
        {
            scene.Load(frame, f, InGap);
            scene.Load(plain, f, InGap);
            session.Process(frame);
            filterOnly.Process(plain);
            if (f == GapStart - 1)
            {
                for (var b = 0; b <= 5; b++)
                {
                    Assert.True(donors.CalibrationSamples(b) > 0, string.Create(CultureInfo.InvariantCulture, $"no calibration sample at age {1 << b}"));
                }
            }
            if (!InGap(f, GapMarker))
            {
                continue;
            }
            var truth = scene.Truth[f][GapMarker];
            var error = (frame.Positions[GapMarker] - truth).Length;
            var filterError = (plain.Positions[GapMarker] - truth).Length;
            fillSquares += error * error;
            filterSquares += filterError * filterError;
            worst = Math.Max(worst, error);
            if (frame.Provenance[GapMarker] == SampleProvenance.RigidBody)
            {
                rigidFrames++;
            }
            else
            {
                Assert.True(f - GapStart < 2, string.Create(CultureInfo.InvariantCulture, $"gap age {f - GapStart + 1}: provenance {frame.Provenance[GapMarker]}"));
            }
            if (f == GapStart + 30)
            {
                // The five other cluster markers first, the independent ones after them.
                var ranking = donors.Ranking(GapMarker);
                Assert.True(ranking.Length >= Scene.ClusterSize - 1, string.Create(CultureInfo.InvariantCulture, $"{ranking.Length} donors ranked"));
                for (var q = 0; q < Scene.ClusterSize - 1; q++)
                {
                    Assert.True(ranking[q] < Scene.ClusterSize, string.Create(CultureInfo.InvariantCulture, $"donor {q} is independent marker {ranking[q]}"));
                }
                ranked = true;
            }
        }
        var fillRms = Math.Sqrt(fillSquares / GapFrames);
        var filterRms = Math.Sqrt(filterSquares / GapFrames);
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"1 s gap: donor fill RMS {fillRms * 1000:F2} mm (worst {worst * 1000:F2} mm), filter alone {filterRms * 1000:F1} mm, {rigidFrames} RigidBody frames"));
        Assert.True(ranked);
        Assert.True(rigidFrames >= GapFrames - 2, string.Create(CultureInfo.InvariantCulture, $"{rigidFrames} RigidBody frames"));
        Assert.True(fillRms < 0.002, string.Create(CultureInfo.InvariantCulture, $"fill RMS {fillRms * 1000:F2} mm"));
        Assert.True(worst < 0.005, string.Create(CultureInfo.InvariantCulture, $"worst fill error {worst * 1000:F2} mm"));
        Assert.True(fillRms * 10 < filterRms, string.Create(CultureInfo.InvariantCulture, $"fill RMS {fillRms * 1000:F2} mm against the filter's {filterRms * 1000:F1} mm"));
        // After the gap the marker is measured again and passes through.
        Assert.Equal(SampleProvenance.Measured, frame.Provenance[GapMarker]);
    }

    /// <summary>The donor stage alone (no guard after it): the sd it offers through the gap grows with the gap's age.
    /// The pooled calibration keeps learning from other markers' shadows meanwhile, so a step may shrink it by a
    /// hair, never by more than 0.5 %.</summary>
    [Fact]
    public void Gap_OfferedSd_GrowsWithGapAge()
    {
        var scene = Noisy.Value;
        var donors = new DonorFillStage(Scene.Markers, Rate);
        var session = new RepairSession(Scene.Names(), Rate, RepairOptions.Default, [donors]);
        var frame = session.CreateFrame(0);
        var previous = 0.0;
        var first = double.NaN;
        var largestDrop = 0.0;
        for (var f = 0; f < GapStart + GapFrames; f++)
        {
            scene.Load(frame, f, InGap);
            session.Process(frame);
            if (!InGap(f, GapMarker))
            {
                continue;
            }
            if (frame.Provenance[GapMarker] != SampleProvenance.RigidBody)
            {
                Assert.True(f - GapStart < 2, string.Create(CultureInfo.InvariantCulture, $"gap age {f - GapStart + 1}: provenance {frame.Provenance[GapMarker]}"));
                continue;
            }
            var sd = (double)frame.SdMetres[GapMarker];
            if (double.IsNaN(first))
            {
                first = sd;
            }
            largestDrop = Math.Max(largestDrop, (previous - sd) / sd);
            Assert.True(sd >= 0.995 * previous, string.Create(CultureInfo.InvariantCulture, $"gap age {f - GapStart + 1}: sd {sd * 1000:F4} mm after {previous * 1000:F4} mm"));
            previous = sd;
        }
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"offered sd {first * 1000:F3} mm at the start of the gap, {previous * 1000:F3} mm after 1 s; largest step down {largestDrop * 100:F3} %"));
        Assert.True(previous > 1.3 * first, string.Create(CultureInfo.InvariantCulture, $"sd {first * 1000:F3} -> {previous * 1000:F3} mm"));
    }

    /// <summary>
    /// Drives the stage directly on a context: without shadows (the calibration stays at its defaults) the sd
    /// offered is exactly sqrt(R + ratio(age)^2 (mean donor distance variance + R)) over the first four trusted
    /// donors of the ranking, and a noise-free rigid cluster is filled exactly.
    /// </summary>
    [Fact]
    public void PairStatistics_IgnoreMeasurementsARunningSwapExchanged()
    {
        // Markers 0 and 1 carry each other's measurements from frame 200 on, marked Swapped (a swap the session is
        // undoing, or wrongly making): their distances to the others must keep what the labels had before, so that
        // the swap judge can still veto a wrong exchange. Measurements marked Accepted with the same content are learned.
        var scene = new Scene(900, 0.0005, 9);
        DonorFillStage Run(MeasurementStatus swappedAs)
        {
            var donors = new DonorFillStage(Scene.Markers, Rate);
            var context = new RepairContext(Scene.Names(), RepairOptions.Default, Rate, 64);
            var frame = new MarkerFrame(Scene.Markers, 0);
            for (var f = 0; f < scene.Frames; f++)
            {
                context.ClearOffers();
                context.FrameNumber = f;
                for (var m = 0; m < Scene.Markers; m++)
                {
                    var exchanged = f >= 200 && m < 2;
                    context.Raw[m] = scene.Measured[f][exchanged ? 1 - m : m];
                    context.StatusArray[m] = exchanged ? swappedAs : MeasurementStatus.Accepted;
                }
                donors.Process(frame, context);
            }
            return donors;
        }
        double MeanDistance(int a, int from, int to)
        {
            var sum = 0.0;
            for (var f = from; f < to; f++)
            {
                sum += (scene.Truth[f][a] - scene.Truth[f][2]).Length;
            }
            return sum / (to - from);
        }
        var before = MeanDistance(0, 100, 200);
        var exchangedDistance = MeanDistance(1, 700, 900);
        Assert.True(Math.Abs(before - exchangedDistance) > 0.01, "the premise: the exchange changes the distance to marker 2");
        var swapped = Run(MeasurementStatus.Swapped);
        Assert.True(Math.Abs(swapped.Pairs.Mean(0, 2) - before) < 0.003, string.Create(CultureInfo.InvariantCulture, $"learned {swapped.Pairs.Mean(0, 2):F4} m, before {before:F4} m"));
        var accepted = Run(MeasurementStatus.Accepted);
        Assert.True(Math.Abs(accepted.Pairs.Mean(0, 2) - exchangedDistance) < 0.003, string.Create(CultureInfo.InvariantCulture, $"learned {accepted.Pairs.Mean(0, 2):F4} m, exchanged {exchangedDistance:F4} m, before {before:F4} m"));
    }

    [Fact]
    public void Fill_OffersMovedSnapshot_WithTheSdOfItsFormula()
    {
        var scene = new Scene(500, 0.0, 5);
        var options = DonorFillOptions.Default with { ShadowRateHz = 1e-6 };
        var donors = new DonorFillStage(Scene.Markers, Rate, options);
        var context = new RepairContext(Scene.Names(), RepairOptions.Default, Rate, 64);
        var frame = new MarkerFrame(Scene.Markers, 0);
        var fresh = new DonorFillStage(Scene.Markers, Rate);
        const int hideFrom = 300;
        var measurementVariance = context.MeasurementSdMetres * context.MeasurementSdMetres;
        for (var f = 0; f < scene.Frames; f++)
        {
            context.ClearOffers();
            context.FrameNumber = f;
            for (var m = 0; m < Scene.Markers; m++)
            {
                // Marker 2 hidden from frame 300 on, cluster marker 1 hidden for a while in its gap (the donors change).
                var hidden = (m == 2 && f >= hideFrom) || (m == 1 && f >= 350 && f < 380);
                context.Raw[m] = hidden ? Vec3.Missing : scene.Measured[f][m];
                context.StatusArray[m] = hidden ? MeasurementStatus.Missing : MeasurementStatus.Accepted;
            }
            donors.Process(frame, context);
            if (f < hideFrom)
            {
                Assert.True(float.IsNaN(context.OfferSd[2]));
                continue;
            }
            Assert.False(donors.Trusted[2]);
            Assert.False(float.IsNaN(context.OfferSd[2]), string.Create(CultureInfo.InvariantCulture, $"frame {f}: no offer"));
            Assert.Equal(SampleProvenance.RigidBody, context.OfferSource[2]);
            var error = (context.OfferPosition[2] - scene.Truth[f][2]).Length;
            Assert.True(error < 1e-9, string.Create(CultureInfo.InvariantCulture, $"frame {f}: noise-free fill off by {error:E2} m"));
            var ranking = donors.Ranking(2);
            double inverse = 0;
            var used = 0;
            for (var q = 0; q < ranking.Length && used < options.Donors; q++)
            {
                if (!donors.Trusted[ranking[q]])
                {
                    continue;
                }
                Assert.True(ranking[q] < Scene.ClusterSize, string.Create(CultureInfo.InvariantCulture, $"frame {f}: donor {ranking[q]} is not in the cluster"));
                var sd = donors.Pairs.Sd(2, ranking[q]);
                inverse += 1.0 / Math.Max(sd * sd, 1e-12);
                used++;
            }
            Assert.Equal(options.Donors, used);
            var age = f - (hideFrom - 1);
            var ratio = donors.ErrorRatio(2, age);
            // No shadow measured: the defaults, as a new stage has them.
            Assert.Equal(fresh.ErrorRatio(2, age), ratio);
            // The donors' spread is the harmonic mean of their distance variances: the fit leans on the steadiest.
            var expected = Math.Sqrt(measurementVariance + (ratio * ratio * ((used / inverse) + measurementVariance)));
            Assert.True(Math.Abs(context.OfferSd[2] - expected) < 1e-6 * expected, string.Create(CultureInfo.InvariantCulture, $"frame {f}: sd {context.OfferSd[2]} against {expected}"));
        }
        for (var b = 0; b < DonorFillStage.Buckets; b++)
        {
            Assert.Equal(0, donors.CalibrationSamples(b));
        }
    }

    [Fact]
    public void Fill_Sd_FollowsTheSteadiestDonors_TheHarmonicMeanOfTheirVariances()
    {
        // The cluster's markers measured with different noise (0.2 to 4 mm): marker 2's four donors have distance
        // spreads of about 0.3 to 2 mm. The fill's stated spread is the harmonic mean of their variances, which the
        // steadiest rule (the fit leans on them), not the plain mean, which the loosest rules.
        double[] noise = [0.0002, 0.0005, 0.0002, 0.001, 0.002, 0.004, 0.001, 0.001, 0.001, 0.001];
        var scene = new Scene(500, 0.0, 5, noisePerMarker: noise);
        var options = DonorFillOptions.Default with { ShadowRateHz = 1e-6 };
        var donors = new DonorFillStage(Scene.Markers, Rate, options);
        var context = new RepairContext(Scene.Names(), RepairOptions.Default, Rate, 64);
        var frame = new MarkerFrame(Scene.Markers, 0);
        const int hideFrom = 300;
        var measurementVariance = context.MeasurementSdMetres * context.MeasurementSdMetres;
        var checkedFrames = 0;
        for (var f = 0; f < scene.Frames; f++)
        {
            context.ClearOffers();
            context.FrameNumber = f;
            for (var m = 0; m < Scene.Markers; m++)
            {
                var hidden = m == 2 && f >= hideFrom;
                context.Raw[m] = hidden ? Vec3.Missing : scene.Measured[f][m];
                context.StatusArray[m] = hidden ? MeasurementStatus.Missing : MeasurementStatus.Accepted;
            }
            donors.Process(frame, context);
            if (f < hideFrom)
            {
                continue;
            }
            Assert.False(float.IsNaN(context.OfferSd[2]), string.Create(CultureInfo.InvariantCulture, $"frame {f}: no offer"));
            var ranking = donors.Ranking(2);
            double inverse = 0, sum = 0;
            var used = 0;
            for (var q = 0; q < ranking.Length && used < options.Donors; q++)
            {
                if (!donors.Trusted[ranking[q]])
                {
                    continue;
                }
                var sd = donors.Pairs.Sd(2, ranking[q]);
                inverse += 1.0 / (sd * sd);
                sum += sd * sd;
                used++;
            }
            var ratio = donors.ErrorRatio(2, f - (hideFrom - 1));
            var harmonic = Math.Sqrt(measurementVariance + (ratio * ratio * ((used / inverse) + measurementVariance)));
            var plain = Math.Sqrt(measurementVariance + (ratio * ratio * ((sum / used) + measurementVariance)));
            Assert.True(Math.Abs(context.OfferSd[2] - harmonic) < 1e-6 * harmonic,
                string.Create(CultureInfo.InvariantCulture, $"frame {f}: sd {context.OfferSd[2] * 1000:F4} mm against the harmonic mean's {harmonic * 1000:F4}"));
            // The scene tells the two apart: the plain mean would state a clearly larger spread.
            Assert.True(plain > 1.2 * harmonic, string.Create(CultureInfo.InvariantCulture, $"frame {f}: plain {plain * 1000:F4} mm, harmonic {harmonic * 1000:F4}"));
            checkedFrames++;
        }
        Assert.Equal(scene.Frames - hideFrom, checkedFrames);
    }

    [Fact]
    public void ErrorRatio_NeverDecreasesWithAge_PooledAndPerMarker()
    {
        var scene = Noisy.Value;
        var stages = RepairStages.WithDonorFill([], Scene.Markers, Rate);
        var donors = Donors(stages);
        var session = new RepairSession(Scene.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        for (var f = 0; f < 700; f++)
        {
            scene.Load(frame, f, InGap);
            session.Process(frame);
            if (f % 100 != 99)
            {
                continue;
            }
            for (var m = -1; m < Scene.Markers; m++)
            {
                var previous = 0.0;
                for (var age = 1; age <= 300; age++)
                {
                    var r = m < 0 ? donors.ErrorRatio(age) : donors.ErrorRatio(m, age);
                    Assert.True(r > 0 && double.IsFinite(r));
                    Assert.True(r >= previous, string.Create(CultureInfo.InvariantCulture, $"frame {f}, marker {m}: ratio {r} at age {age} after {previous}"));
                    previous = r;
                }
            }
        }
    }

    [Fact]
    public void Spike_OnClusterMarker_IsCorrectedNearTheTruth()
    {
        var scene = Noisy.Value;
        var stages = RepairStages.WithDonorFill([], Scene.Markers, Rate);
        var session = new RepairSession(Scene.Names(), Rate, RepairOptions.Default, stages);
        var filterOnly = new RepairSession(Scene.Names(), Rate, RepairOptions.Default);
        var frame = session.CreateFrame(0);
        var plain = filterOnly.CreateFrame(0);
        const int spikeFrame = 400;
        const int marker = 3;
        for (var f = 0; f <= spikeFrame + 5; f++)
        {
            scene.Load(frame, f, static (_, _) => false);
            scene.Load(plain, f, static (_, _) => false);
            if (f == spikeFrame)
            {
                var spiked = scene.Measured[f][marker] + new Vec3(0.06, -0.048, 0.064); // 100 mm
                frame.SetMeasured(marker, spiked, float.NaN);
                plain.SetMeasured(marker, spiked, float.NaN);
            }
            session.Process(frame);
            filterOnly.Process(plain);
            if (f != spikeFrame)
            {
                continue;
            }
            Assert.Equal(MeasurementStatus.Rejected, session.Context.Status[marker]);
            var provenance = frame.Provenance[marker];
            Assert.True(provenance is SampleProvenance.Corrected or SampleProvenance.RigidBody, provenance.ToString());
            var error = (frame.Positions[marker] - scene.Truth[f][marker]).Length;
            output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"spike corrected to {error * 1000:F2} mm ({provenance}); filter alone {(plain.Positions[marker] - scene.Truth[f][marker]).Length * 1000:F2} mm"));
            Assert.True(error < 0.010, string.Create(CultureInfo.InvariantCulture, $"corrected {error * 1000:F1} mm off"));
            // The donor fill took part: the output is not the filter's extrapolation alone.
            Assert.True((frame.Positions[marker] - plain.Positions[marker]).Length > 1e-6);
        }
        Assert.Equal(SampleProvenance.Measured, frame.Provenance[marker]);
    }

    [Fact]
    public void Process_SteadyState_WithGapsStartingAndEnding_AllocatesNothing()
    {
        var scene = Noisy.Value;
        static bool Hidden(int f, int m) =>
            (m == 0 && f >= 300 && f < 400) || (m == 2 && f >= 350 && f < 420) || (m == 7 && f >= 500 && f < 560)
            || (m == 4 && f % 97 == 0) || (m == 1 && f >= 600 && f < 700) || (m == 5 && f >= 610 && f < 640);
        Func<int, int, bool> hidden = Hidden;
        long Run(int measureFrom)
        {
            var stages = RepairStages.WithDonorFill([], Scene.Markers, Rate);
            var session = new RepairSession(Scene.Names(), Rate, RepairOptions.Default, stages);
            var frame = session.CreateFrame(0);
            for (var f = 0; f < measureFrom; f++)
            {
                scene.Load(frame, f, hidden);
                session.Process(frame);
            }
            var before = GC.GetAllocatedBytesForCurrentThread();
            for (var f = measureFrom; f < scene.Frames; f++)
            {
                scene.Load(frame, f, hidden);
                session.Process(frame);
            }
            return GC.GetAllocatedBytesForCurrentThread() - before;
        }
        // Warm-ups run every path once (type loading, tiered JIT), whatever ran before in this process.
        for (var w = 0; w < 3; w++)
        {
            Run(scene.Frames);
        }
        var least = long.MaxValue;
        for (var r = 0; r < 3; r++)
        {
            least = Math.Min(least, Run(240));
        }
        Assert.Equal(0, least);
    }

    [Fact]
    public void Reset_ForgetsCalibrationAndStatistics_NoFillUntilTheyRebuild()
    {
        var scene = Noisy.Value;
        var stages = RepairStages.WithDonorFill([], Scene.Markers, Rate);
        var donors = Donors(stages);
        var fresh = new DonorFillStage(Scene.Markers, Rate);
        var session = new RepairSession(Scene.Names(), Rate, RepairOptions.Default, stages);
        var frame = session.CreateFrame(0);
        for (var f = 0; f < 400; f++)
        {
            scene.Load(frame, f, InGap);
            session.Process(frame);
        }
        Assert.True(donors.CalibrationSamples(0) > 0);
        var changed = false;
        for (var age = 1; age <= 256; age *= 2)
        {
            changed |= donors.ErrorRatio(age) != fresh.ErrorRatio(age);
        }
        Assert.True(changed, "the calibration never moved from its defaults");

        session.Reset();
        Assert.Equal(0.6, donors.ErrorRatio(1), 12);
        Assert.Equal(12.0, donors.ErrorRatio(256), 12);
        for (var b = 0; b < DonorFillStage.Buckets; b++)
        {
            Assert.Equal(0, donors.CalibrationSamples(b));
        }
        for (var age = 1; age <= 300; age++)
        {
            Assert.Equal(fresh.ErrorRatio(age), donors.ErrorRatio(age));
            for (var m = 0; m < Scene.Markers; m++)
            {
                Assert.Equal(fresh.ErrorRatio(m, age), donors.ErrorRatio(m, age));
            }
        }
        for (var i = 0; i < Scene.Markers; i++)
        {
            Assert.True(donors.Ranking(i).IsEmpty);
            for (var j = i + 1; j < Scene.Markers; j++)
            {
                Assert.Equal(0, donors.Pairs.Count(i, j));
            }
        }

        // Right after the reset: a gap gets no fill (no pair has its statistics yet).
        static bool EarlyThenLateGap(int f, int m) => m == GapMarker && ((f >= 410 && f < 440) || (f >= 700 && f < 730));
        for (var f = 400; f < 740; f++)
        {
            scene.Load(frame, f, EarlyThenLateGap);
            session.Process(frame);
            if (f >= 410 && f < 440)
            {
                Assert.NotEqual(SampleProvenance.RigidBody, frame.Provenance[GapMarker]);
                Assert.True(donors.Ranking(GapMarker).IsEmpty, string.Create(CultureInfo.InvariantCulture, $"frame {f}: donors ranked"));
            }
            if (f >= 705 && f < 730)
            {
                // Rebuilt: the fill is back.
                Assert.Equal(SampleProvenance.RigidBody, frame.Provenance[GapMarker]);
            }
        }
    }
}
