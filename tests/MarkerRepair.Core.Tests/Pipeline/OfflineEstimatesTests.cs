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
    public void AnOverconfidentFill_ThatDisagreesWithTheOtherTwo_IsBroughtBackToTheLimit_AndTheOthersKeepTheirs()
    {
        // The pelvis of the tennis serve at frame 113: the forward donor fill 118 mm off stating 11 mm per axis, the
        // backward fill and the reconstruction near the truth.
        Vec3[] p = [new(0.118, 0, 0), new(0.02, 0.03, 0), new(0.0, -0.015, 0.01)];
        double[] variance = [Sq(11), Sq(25), Sq(16)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Other, Kind.Other, Kind.Other]);
        Assert.True(Math.Sqrt(variance[0]) * 1000 > 2 * 11, $"{Math.Sqrt(variance[0]) * 1000:F1} mm");
        Assert.Equal(Sq(25), variance[1], 12);
        Assert.Equal(Sq(16), variance[2], 12);
        // Its squared difference per axis from the others' fusion is now the limit times the variances' sum: no more
        // (it is raised enough), no less (the fusion moves continuously as a disagreement grows through the limit).
        Assert.Equal(OfflineEstimates.ConsistencyLimit, Disagreement(p, variance, 0, [Kind.Other, Kind.Other, Kind.Other]), 9);
    }

    [Fact]
    public void EstimatesThatAgree_KeepTheirUncertainty()
    {
        Vec3[] p = [new(0.01, 0, 0), new(0, 0.012, 0), new(0, 0, -0.008)];
        double[] variance = [Sq(10), Sq(12), Sq(9)];
        var before = (double[])variance.Clone();
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Other, Kind.Smoother, Kind.Other]);
        Assert.Equal(before, variance);
    }

    [Fact]
    public void OfTwoEstimatesThatDisagree_NeitherIsBlamed()
    {
        Vec3[] p = [new(0.3, 0, 0), Vec3.Zero];
        double[] variance = [Sq(5), Sq(5)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Other, Kind.Other]);
        Assert.Equal(new[] { Sq(5), Sq(5) }, variance);
    }

    [Fact]
    public void APassesFilterBesideTheSmoother_DoesNotOutvoteTheReconstruction()
    {
        // The forward filter and the smoother extrapolate the same way (the same measurements); the reconstruction of a
        // low-rank take is exact and sure. Two voices: nothing is blamed, so the fusion takes the reconstruction.
        Vec3[] p = [new(0.19, 0, 0), new(0.15, 0.01, 0), Vec3.Zero];
        double[] variance = [Sq(61), Sq(85), Sq(0.5)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Filter, Kind.Smoother, Kind.Other]);
        Assert.Equal(Sq(0.5), variance[2], 15);
    }

    [Fact]
    public void WhenTheSmootherIsBlamed_ThePassesFilterEstimatesLoseTheirWeightWithIt()
    {
        Vec3[] p = [new(0.2, 0, 0), new(0.2, 0.002, 0), new(0.005, 0, 0), new(0, 0.004, 0)];
        double[] variance = [Sq(8), Sq(6), Sq(10), Sq(12)];
        OfflineEstimates.MakeConsistent(p, variance, [Kind.Filter, Kind.Smoother, Kind.Other, Kind.Other]);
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
            kind[c] = (Kind)rng.Next(0, 3);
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
    public void TheFusion_WeighsTheSourcesByTheirUncertainty_NamesTheSurestOne_AndKeepsEachSampleToItsOwnEstimates()
    {
        // Two markers, four frames. Marker 0 is missing in frames 1 and 2, marker 1 in frame 2; every other sample is
        // accepted and must not be touched.
        var take = new Take(100, 0, ["A", "B"], 4);
        for (var f = 0; f < 4; f++)
        {
            take.Set(f, 0, new Vec3(f, 0, 0));
            take.Set(f, 1, new Vec3(0, f, 0));
        }
        take.Set(1, 0, Vec3.Missing);
        take.Set(2, 0, Vec3.Missing);
        take.Set(2, 1, Vec3.Missing);
        var output = take.Clone();
        output.EnsureProvenance();
        output.EnsureResiduals();
        var accepted = Enumerable.Range(0, 8).Select(i => take.Positions[i].IsValid).ToArray();
        int A1 = 1 * 2 + 0, A2 = 2 * 2 + 0, B2 = 2 * 2 + 1;
        var forwardSd = new float[8];
        // A1: forward filter 4 mm off in x (sd 4), backward skeleton 2 mm off in y (sd 2), smoother 1 mm off in z (sd 2),
        // reconstruction exact (sd 1). The forward filter estimate is not a voice beside the smoother; three voices
        // agree, so nothing is raised.
        var truthA1 = new Vec3(1, 0, 0);
        output.Set(1, 0, truthA1 + new Vec3(0.004, 0, 0));
        output.Provenance![A1] = SampleProvenance.Predicted;
        forwardSd[A1] = 0.004f;
        // A2: the forward donor fill 300 mm off and sure of itself (sd 5 mm), the backward fill and the reconstruction
        // near the truth: the consistency test must take the forward fill's weight.
        var truthA2 = new Vec3(2, 0, 0);
        output.Set(2, 0, truthA2 + new Vec3(0.3, 0, 0));
        output.Provenance[A2] = SampleProvenance.RigidBody;
        forwardSd[A2] = 0.005f;
        // B2: a forward estimate with no usable uncertainty (+inf, a late jump) and nothing else: left as it is.
        output.Set(2, 1, new Vec3(9, 9, 9));
        output.Provenance[B2] = SampleProvenance.Measured;
        forwardSd[B2] = float.PositiveInfinity;
        var estimates = new OfflineEstimates(accepted);
        estimates.SetBackward(A1, truthA1 + new Vec3(0, 0.002, 0), 0.002f, SampleProvenance.Skeleton);
        estimates.SetBackward(A2, truthA2 + new Vec3(0, 0.004, 0), 0.006f, SampleProvenance.RigidBody);
        estimates.SetBackward(0, new Vec3(7, 7, 7), 0.001f, SampleProvenance.RigidBody);   // accepted: ignored
        var pca = new Vec3[8];
        Array.Fill(pca, Vec3.Missing);
        var pcaSd = Enumerable.Repeat(float.NaN, 8).ToArray();
        pca[A1] = truthA1;
        pcaSd[A1] = 0.001f;
        pca[A2] = truthA2 + new Vec3(0, -0.003, 0);
        pcaSd[A2] = 0.008f;
        estimates.UseReconstruction(pca, pcaSd, maxSdMetres: 1.0);
        for (var i = 0; i < 8; i++)
        {
            var smoothed = i == A1 ? truthA1 + new Vec3(0, 0, 0.001) : Vec3.Missing;
            estimates.Fuse(i, output, forwardSd[i], smoothed, i == A1 ? 0.002f : float.NaN, SampleProvenance.Predicted);
        }

        // A1: plain inverse variance of all four (weights 1/16, 1/4, 1/4, 1 per mm squared); the residual counts the voices.
        var w = 1.0 / 16 + 1.0 / 4 + 1.0 / 4 + 1.0;
        var expected = ((truthA1 + new Vec3(0.004, 0, 0)) / 16 + (truthA1 + new Vec3(0, 0.002, 0)) / 4 + (truthA1 + new Vec3(0, 0, 0.001)) / 4 + truthA1) / w;
        Assert.True((output.Get(1, 0) - expected).Length < 1e-9, $"{output.Get(1, 0)}");
        Assert.Equal(SampleProvenance.Reconstructed, output.Provenance[A1]);
        Assert.Equal(Math.Sqrt(1 / (w - 1.0 / 16)) / 1000, output.Residuals![A1], 6);
        // A2: without the test the 5 mm donor fill would carry 0.48 of the weight and put the sample 145 mm off.
        Assert.True((output.Get(2, 0) - truthA2).Length < 0.03, $"{(output.Get(2, 0) - truthA2).Length * 1000:F1} mm off");
        Assert.Equal(SampleProvenance.RigidBody, output.Provenance[A2]);
        Assert.True(output.Residuals[A2] > 0.004f);
        // B2: untouched; accepted samples untouched.
        Assert.Equal(new Vec3(9, 9, 9), output.Get(2, 1));
        Assert.Equal(SampleProvenance.Measured, output.Provenance[B2]);
        for (var i = 0; i < 8; i++)
        {
            if (accepted[i])
            {
                Assert.Equal(take.Positions[i], output.Positions[i]);
            }
        }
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
