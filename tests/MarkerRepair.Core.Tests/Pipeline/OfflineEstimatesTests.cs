using FsCheck.Xunit;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using Kind = MarkerRepair.Core.Pipeline.OfflineEstimates.EstimateKind;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>The offline fusion's consistency test (<see cref="OfflineEstimates.MakeConsistent"/>) and the fusion.</summary>
public sealed class OfflineEstimatesTests
{
    private static double Sq(double sdMm) => sdMm * sdMm * 1e-6;

    [Fact]
    public void AnOverconfidentFill_ThatDisagreesWithTheOtherTwo_IsMadeToAgree_AndTheOthersKeepTheirs()
    {
        // The pelvis of the tennis serve at frame 113: the forward donor fill 118 mm off stating 11 mm per axis, the
        // backward fill and the reconstruction near the truth.
        Vec3[] p = [new(0.118, 0, 0), new(0.02, 0.03, 0), new(0.0, -0.015, 0.01)];
        double[] variance = [Sq(11), Sq(25), Sq(16)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Stage, Kind.Stage, Kind.Reconstruction]);
        Assert.True(Math.Sqrt(variance[0]) * 1000 > 50, $"{Math.Sqrt(variance[0]) * 1000:F1} mm");
        Assert.Equal(Sq(25), variance[1], 12);
        Assert.Equal(Sq(16), variance[2], 12);
        // It now agrees: its squared difference per axis from the others' fusion is no more than the variances' sum.
        Assert.True(Disagreement(p, variance, 0, [Kind.Stage, Kind.Stage, Kind.Reconstruction]) <= 1.0 + 1e-9);
    }

    [Fact]
    public void EstimatesThatAgree_KeepTheirUncertainty()
    {
        Vec3[] p = [new(0.01, 0, 0), new(0, 0.012, 0), new(0, 0, -0.008)];
        double[] variance = [Sq(10), Sq(12), Sq(9)];
        var before = (double[])variance.Clone();
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Stage, Kind.Smoother, Kind.Reconstruction]);
        Assert.Equal(before, variance);
    }

    [Fact]
    public void OfTwoEstimatesThatDisagree_NeitherIsBlamed()
    {
        Vec3[] p = [new(0.3, 0, 0), Vec3.Zero];
        double[] variance = [Sq(5), Sq(5)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Stage, Kind.Reconstruction]);
        Assert.Equal(new[] { Sq(5), Sq(5) }, variance);
    }

    [Fact]
    public void APassesFilterBesideTheSmoother_DoesNotOutvoteTheReconstruction()
    {
        // The forward filter and the smoother extrapolate the same way (the same measurements); the reconstruction of a
        // low-rank take is exact and sure. Two voices: nothing is blamed, so the fusion takes the reconstruction.
        Vec3[] p = [new(0.19, 0, 0), new(0.15, 0.01, 0), Vec3.Zero];
        double[] variance = [Sq(61), Sq(85), Sq(0.5)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Filter, Kind.Smoother, Kind.Reconstruction]);
        Assert.Equal(Sq(0.5), variance[2], 15);
    }

    [Fact]
    public void WhenTheSmootherIsBlamed_ThePassesFilterEstimatesLoseTheirWeightWithIt()
    {
        Vec3[] p = [new(0.2, 0, 0), new(0.2, 0.002, 0), new(0.005, 0, 0), new(0, 0.004, 0)];
        double[] variance = [Sq(8), Sq(6), Sq(10), Sq(12)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Filter, Kind.Smoother, Kind.Stage, Kind.Reconstruction]);
        var factor = variance[1] / Sq(6);
        Assert.True(factor > 10, $"smoother's variance raised {factor:F1} times");
        Assert.Equal(factor, variance[0] / Sq(8), 9);
        Assert.Equal(Sq(10), variance[2], 12);
        Assert.Equal(Sq(12), variance[3], 12);
    }

    [Property(MaxTest = 300)]
    public bool UncertaintiesOnlyGrow_AndAgreeingVoicesAreLeftAlone(int seed)
    {
        var rng = new Random(seed);
        var count = rng.Next(1, 5);
        // Half the cases spread over a few millimetres (mostly agreeing), half over 40 cm.
        var spread = rng.Next(2) == 0 ? 0.004 : 0.4;
        var p = new Vec3[count];
        var variance = new double[count];
        var kind = new Kind[count];
        for (var c = 0; c < count; c++)
        {
            p[c] = new Vec3(rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble() - 0.5) * spread;
            variance[c] = Sq(1 + 100 * rng.NextDouble());
            kind[c] = (Kind)rng.Next(0, 4);
        }
        var before = (double[])variance.Clone();
        OfflineEstimates.MakeConsistent(p, variance, kind);
        var grew = Enumerable.Range(0, count).All(c => variance[c] >= before[c]);
        var allAgreed = Enumerable.Range(0, count).All(c => !Votes(kind, c) || Disagreement(p, before, c, kind) <= OfflineEstimates.ConsistencyLimit);
        var voices = Enumerable.Range(0, count).Count(c => Votes(kind, c));
        var unchangedWhenAgreeing = (!allAgreed && voices >= 3) || before.SequenceEqual(variance);
        return grew && unchangedWhenAgreeing;
    }

    [Fact]
    public void TheFusion_WeighsTheSourcesByTheirUncertainty_AndNamesTheSurestOne()
    {
        // One marker, three frames, the middle one missing: the forward pass left a filter prediction, the smoother and the
        // reconstruction give theirs.
        var take = new Take(100, 0, ["M"], 3);
        take.Set(0, 0, Vec3.Zero);
        take.Set(2, 0, Vec3.Zero);
        var output = take.Clone();
        output.EnsureProvenance();
        output.EnsureResiduals();
        output.Set(1, 0, new Vec3(0.004, 0, 0));
        output.Provenance![1] = SampleProvenance.Predicted;
        bool[] accepted = [true, false, true];
        var estimates = new OfflineEstimates(accepted);
        estimates.Set(OfflineEstimates.Smoother, 1, new Vec3(0, 0.002, 0), 0.002f, SampleProvenance.Predicted);
        estimates.SetReconstruction([Vec3.Missing, new Vec3(0, 0, 0.001), Vec3.Missing], [float.NaN, 0.001f, float.NaN], 1.0);
        estimates.Fuse(take, output, [0f, 0.004f, 0f]);
        // Inverse-variance weights 1/16, 1/4, 1/1 (per mm squared), none disagreeing beyond the limit.
        var w = 1.0 / 16 + 1.0 / 4 + 1.0;
        var expected = (new Vec3(0.004, 0, 0) / 16 + new Vec3(0, 0.002, 0) / 4 + new Vec3(0, 0, 0.001)) / w;
        Assert.True((output.Get(1, 0) - expected).Length < 1e-9, $"{output.Get(1, 0)}");
        Assert.Equal(SampleProvenance.Reconstructed, output.Provenance[1]);
        Assert.Equal(Math.Sqrt(1 / w) / 1000, output.Residuals![1], 6);
        // Accepted samples are not touched.
        Assert.Equal(Vec3.Zero, output.Get(0, 0));
    }

    /// <summary>Whether estimate <paramref name="c"/> is a voice of the test: a pass's filter estimate is not beside the smoother's.</summary>
    private static bool Votes(Kind[] kind, int c) => !(kind[c] == Kind.Filter && kind.Contains(Kind.Smoother));

    /// <summary>The squared difference per axis of voice <paramref name="c"/> from the fusion of the other voices, over the
    /// sum of the two variances.</summary>
    private static double Disagreement(Vec3[] p, double[] variance, int c, Kind[] kind)
    {
        var sum = Vec3.Zero;
        double weights = 0;
        for (var o = 0; o < p.Length; o++)
        {
            if (o != c && Votes(kind, o))
            {
                sum += p[o] * (1 / variance[o]);
                weights += 1 / variance[o];
            }
        }
        if (weights == 0)
        {
            return 0;
        }
        var others = 1 / weights;
        return (p[c] - sum * others).LengthSquared / 3 / (variance[c] + others);
    }
}
