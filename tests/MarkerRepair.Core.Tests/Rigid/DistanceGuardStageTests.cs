using System.Globalization;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>
/// <see cref="DistanceGuardStage"/>: a candidate (the filter's prediction, the best offer) for a hidden marker whose
/// distances to its measured donors lie outside the range those pairs have shown (widened by 10 mm) loses certainty
/// by exactly the RMS excess (in quadrature, per axis); inside the range, or for a measured marker, nothing changes.
/// </summary>
public sealed class DistanceGuardStageTests(ITestOutputHelper output)
{
    private const double Rate = 120;
    private const int Hidden = 0;

    /// <summary>The guard's excess for a candidate, computed here from the donor stage's ranking and pair ranges:
    /// the mean square of max(d - max, min - d) - 10 mm - 3 pair sd (where positive) over the first six measured ranked
    /// donors that have a range.</summary>
    private static double ExpectedExcess2(DonorFillStage donors, int marker, Vec3 candidate, ReadOnlySpan<Vec3> measured, out int used)
    {
        used = 0;
        var sum = 0.0;
        var ranking = donors.Ranking(marker);
        for (var q = 0; q < ranking.Length && used < DistanceGuardStage.Constraints; q++)
        {
            var j = ranking[q];
            var sd = donors.Pairs.Sd(marker, j);
            if (!donors.Trusted[j] || double.IsNaN(sd) || !donors.Pairs.TryRange(marker, j, out var min, out var max))
            {
                continue;
            }
            used++;
            var d = (candidate - measured[j]).Length;
            var off = Math.Max(d - max, min - d) - DistanceGuardStage.ToleranceFloorMetres - (DistanceGuardStage.ToleranceSds * sd);
            if (off > 0)
            {
                sum += off * off;
            }
        }
        return used == 0 ? 0 : sum / used;
    }

    /// <summary>A donor stage and its guard on a context, fed <paramref name="frames"/> frames of the scene with every
    /// marker measured, then one frame with marker <see cref="Hidden"/> missing (the gap starts, the donors are ranked).</summary>
    private static (DonorFillStage Donors, DistanceGuardStage Guard, RepairContext Context, MarkerFrame Frame, DonorFillStageTests.Scene Scene) StartGap(int frames)
    {
        var scene = new DonorFillStageTests.Scene(frames + 1, 0.0005, 23);
        var donors = new DonorFillStage(DonorFillStageTests.Scene.Markers, Rate);
        var guard = new DistanceGuardStage(donors);
        var context = new RepairContext(DonorFillStageTests.Scene.Names(), RepairOptions.Default, Rate, 64);
        var frame = new MarkerFrame(DonorFillStageTests.Scene.Markers, 0);
        for (var f = 0; f <= frames; f++)
        {
            context.ClearOffers();
            context.FrameNumber = f;
            for (var m = 0; m < DonorFillStageTests.Scene.Markers; m++)
            {
                var hidden = m == Hidden && f == frames;
                context.Raw[m] = hidden ? Vec3.Missing : scene.Measured[f][m];
                context.StatusArray[m] = hidden ? MeasurementStatus.Missing : MeasurementStatus.Accepted;
                context.PredictedPosition[m] = scene.Truth[f][m];
                context.PredictedSd[m] = 0.001f;
            }
            donors.Process(frame, context);
        }
        return (donors, guard, context, frame, scene);
    }

    [Fact]
    public void Candidates_InsideTheRange_AreLeftAlone()
    {
        var (donors, guard, context, frame, scene) = StartGap(300);
        Assert.False(donors.Ranking(Hidden).IsEmpty);
        // The donor fill's own offer (consistent with the cluster) and a prediction at the truth.
        Assert.False(float.IsNaN(context.OfferSd[Hidden]));
        context.PredictedPosition[Hidden] = scene.Truth[300][Hidden];
        context.PredictedSd[Hidden] = 0.0005f;
        var offerSd = context.OfferSd[Hidden];
        Assert.Equal(0, ExpectedExcess2(donors, Hidden, context.OfferPosition[Hidden], context.Measurements, out var used));
        Assert.True(used >= 5, string.Create(CultureInfo.InvariantCulture, $"{used} donors with a range"));
        guard.Process(frame, context);
        Assert.Equal(0.0005f, context.PredictedSd[Hidden]);
        Assert.Equal(offerSd, context.OfferSd[Hidden]);
    }

    [Fact]
    public void Candidates_OutsideTheRange_LoseCertaintyByTheirExcess_SoTheConsistentOfferWins()
    {
        var (donors, guard, context, frame, scene) = StartGap(300);
        var truth = scene.Truth[300][Hidden];
        // The prediction flew 80 mm off, with the confidence of a filter that does not know it; the donor fill's
        // offer is consistent but, before the guard, less certain than the prediction.
        var predicted = truth + new Vec3(0.08, 0.0, -0.01);
        context.PredictedPosition[Hidden] = predicted;
        context.PredictedSd[Hidden] = 0.0005f;
        var offerSd = context.OfferSd[Hidden];
        Assert.True(offerSd > context.PredictedSd[Hidden], string.Create(CultureInfo.InvariantCulture, $"offer sd {offerSd}"));
        // A measured marker's prediction far off is none of the guard's business.
        const int measuredMarker = 3;
        context.PredictedPosition[measuredMarker] = scene.Truth[300][measuredMarker] + new Vec3(0.2, 0, 0);
        var measuredSd = context.PredictedSd[measuredMarker];

        var excess2 = ExpectedExcess2(donors, Hidden, predicted, context.Measurements, out _);
        Assert.True(excess2 > 0.01 * 0.01, string.Create(CultureInfo.InvariantCulture, $"excess {Math.Sqrt(excess2) * 1000:F1} mm"));
        guard.Process(frame, context);
        var sd0 = (double)0.0005f;
        var expected = Math.Sqrt((sd0 * sd0) + (excess2 / 3));
        output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"80 mm off: RMS excess {Math.Sqrt(excess2) * 1000:F1} mm, prediction sd 0.5 mm -> {context.PredictedSd[Hidden] * 1000:F2} mm; offer sd {offerSd * 1000:F2} mm"));
        Assert.True(Math.Abs(context.PredictedSd[Hidden] - expected) < 1e-6 * expected, string.Create(CultureInfo.InvariantCulture, $"sd {context.PredictedSd[Hidden]} against {expected}"));
        Assert.Equal(offerSd, context.OfferSd[Hidden]); // consistent: unchanged
        Assert.True(context.OfferSd[Hidden] < context.PredictedSd[Hidden], "the consistent offer should now be the more certain");
        Assert.Equal(measuredSd, context.PredictedSd[measuredMarker]);

        // An offer as far off is treated the same way.
        context.OfferPosition[Hidden] = predicted;
        context.OfferSd[Hidden] = 0.003f;
        guard.Process(frame, context);
        var offer0 = (double)0.003f;
        var expectedOffer = Math.Sqrt((offer0 * offer0) + (excess2 / 3));
        Assert.True(Math.Abs(context.OfferSd[Hidden] - expectedOffer) < 1e-6 * expectedOffer, string.Create(CultureInfo.InvariantCulture, $"offer sd {context.OfferSd[Hidden]} against {expectedOffer}"));
    }

    /// <summary>A cluster of six markers circling (radius 0.2 m at 1.5 rev/s: 19 m/s^2) and turning slowly.</summary>
    private static Vec3[][] Circling(int frames, int seed)
    {
        Vec3[] offsets = [new(0.08, 0, 0), new(-0.06, 0.05, 0.02), new(0.01, -0.07, 0.04), new(0.03, 0.04, -0.08), new(-0.05, -0.03, -0.05), new(0.0, 0.09, 0.06)];
        var rng = new Random(seed);
        var result = new Vec3[frames][];
        for (var f = 0; f < frames; f++)
        {
            var t = f / Rate;
            var w = 2 * Math.PI * 1.5;
            var centre = new Vec3(0.2 * Math.Cos(w * t), 1.0, 0.2 * Math.Sin(w * t));
            var rotation = Quat.FromAxisAngle(new Vec3(0, 1, 0), 0.5 * t);
            result[f] = new Vec3[offsets.Length];
            for (var m = 0; m < offsets.Length; m++)
            {
                result[f][m] = centre + rotation.Rotate(offsets[m]) + RandomGeometry.Gaussian(rng, 0.0005);
            }
        }
        return result;
    }

    /// <summary>
    /// Through a session: marker 0 of a circling cluster hidden together with three of its donors (two left: no
    /// donor fill), so the output is the filter's constant-velocity extrapolation, which leaves the circle. With the
    /// guard its sd grows by the excess of its distances to the two measured donors (exactly: in quadrature, per axis);
    /// without it, it does not; while the extrapolation is still within the range, the sd is the same.
    /// </summary>
    [Fact]
    public void Session_ExtrapolationLeavingTheCluster_IsLessCertainWithTheGuard()
    {
        const int markers = 6;
        const int gapStart = 360;
        const int gapFrames = 30;
        var positions = Circling(gapStart + gapFrames + 10, 31);
        string[] names = ["A", "B", "C", "D", "E", "F"];
        var withGuard = RepairStages.WithDonorFill([], markers, Rate);
        var donors = (DonorFillStage)withGuard[0];
        var guarded = new RepairSession(names, Rate, RepairOptions.Default, withGuard);
        var unguarded = new RepairSession(names, Rate, RepairOptions.Default, [new DonorFillStage(markers, Rate)]);
        var a = guarded.CreateFrame(0);
        var b = unguarded.CreateFrame(0);
        var equalFrames = 0;
        var inflatedFrames = 0;
        double lastGuardedSd = double.NaN, lastPlainSd = double.NaN;
        for (var f = 0; f < positions.Length; f++)
        {
            foreach (var frame in new[] { a, b })
            {
                frame.FrameNumber = f;
                for (var m = 0; m < markers; m++)
                {
                    if (m <= 3 && f >= gapStart && f < gapStart + gapFrames)
                    {
                        frame.SetMissing(m);
                    }
                    else
                    {
                        frame.SetMeasured(m, positions[f][m], float.NaN);
                    }
                }
            }
            guarded.Process(a);
            unguarded.Process(b);
            if (f < gapStart || f >= gapStart + gapFrames)
            {
                continue;
            }
            // Two donors measured: no fill, the filter's prediction in both, at the same place.
            Assert.Equal(SampleProvenance.Predicted, a.Provenance[Hidden]);
            Assert.Equal(SampleProvenance.Predicted, b.Provenance[Hidden]);
            Assert.Equal(b.Positions[Hidden], a.Positions[Hidden]);
            var excess2 = ExpectedExcess2(donors, Hidden, a.Positions[Hidden], guarded.Context.Measurements, out var used);
            Assert.Equal(2, used);
            var plainSd = (double)b.SdMetres[Hidden];
            var expected = Math.Sqrt((plainSd * plainSd) + (excess2 / 3));
            Assert.True(Math.Abs(a.SdMetres[Hidden] - expected) <= 1e-6 * expected, string.Create(CultureInfo.InvariantCulture, $"frame {f}: sd {a.SdMetres[Hidden]} against {expected}"));
            if (excess2 == 0)
            {
                Assert.Equal(b.SdMetres[Hidden], a.SdMetres[Hidden]);
                equalFrames++;
            }
            else if (a.SdMetres[Hidden] > b.SdMetres[Hidden])
            {
                inflatedFrames++;
            }
            if (f == gapStart + gapFrames - 1)
            {
                lastGuardedSd = a.SdMetres[Hidden];
                lastPlainSd = b.SdMetres[Hidden];
                output.WriteLine(string.Create(CultureInfo.InvariantCulture, $"after {gapFrames} frames: off by {(a.Positions[Hidden] - positions[f][Hidden]).Length * 1000:F0} mm, sd {b.SdMetres[Hidden] * 1000:F1} mm without the guard, {a.SdMetres[Hidden] * 1000:F1} mm with it"));
            }
        }
        Assert.True(equalFrames >= 1, "the extrapolation never was within the range");
        Assert.True(inflatedFrames >= 20, string.Create(CultureInfo.InvariantCulture, $"{inflatedFrames} frames with a larger sd"));
        var last = gapStart + gapFrames - 1;
        Assert.True(lastGuardedSd - lastPlainSd > 0.05, string.Create(CultureInfo.InvariantCulture, $"sd {lastPlainSd * 1000:F1} mm without the guard, {lastGuardedSd * 1000:F1} mm with it, at frame {last}"));
    }

    [Fact]
    public void Constructor_NeedsADonorStage()
    {
        Assert.Throws<ArgumentNullException>(() => new DistanceGuardStage(null!));
        var guard = new DistanceGuardStage(new DonorFillStage(3, Rate));
        Assert.Equal(FrameStagePoint.Skeleton, guard.Point);
    }
}
