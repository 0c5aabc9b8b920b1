using MarkerRepair.Core.Synthesis;

namespace MarkerRepair.Core.Tests.Synthesis;

public sealed class Xoshiro256Tests
{
    [Fact]
    public void SplitMix64_FromZero_GivesThePublishedFirstOutputs()
    {
        ulong state = 0;
        Assert.Equal(0xE220A8397B1DCDAFUL, Xoshiro256.SplitMix64(ref state));
        Assert.Equal(0x6E789E6AA1B965F4UL, Xoshiro256.SplitMix64(ref state));
    }

    [Fact]
    public void Xoshiro256StarStar_SeededBySplitMixFromZero_MatchesAnIndependentImplementation()
    {
        // Reference values computed with a separate Python implementation of xoshiro256**.
        var rng = new Xoshiro256(0);
        Assert.Equal(0x99EC5F36CB75F2B4UL, rng.NextUInt64());
        Assert.Equal(0xBF6E1F784956452AUL, rng.NextUInt64());
        Assert.Equal(0x1A5F849D4933E6E0UL, rng.NextUInt64());
    }

    [Fact]
    public void Draws_StayInRange_AndHaveTheRightMoments()
    {
        var rng = Xoshiro256.ForStream(5, 1);
        var counts = new int[7];
        double sum = 0, sumSq = 0;
        const int n = 200_000;
        for (var i = 0; i < n; i++)
        {
            var k = rng.NextInt(7);
            Assert.InRange(k, 0, 6);
            counts[k]++;
            var u = rng.NextDouble();
            Assert.InRange(u, 0.0, 0.9999999999999999);
            var g = rng.NextGaussian();
            sum += g;
            sumSq += g * g;
        }
        foreach (var c in counts)
        {
            Assert.InRange(c, n / 7 * 0.97, n / 7 * 1.03);
        }
        Assert.InRange(sum / n, -0.01, 0.01);
        Assert.InRange(sumSq / n, 0.98, 1.02);
        Assert.InRange(rng.NextInt(3, 5), 3, 5);
    }

    [Fact]
    public void Streams_OfOneSeed_AreIndependent_AndSeedsDiffer()
    {
        Assert.NotEqual(Xoshiro256.ForStream(1, 1).NextUInt64(), Xoshiro256.ForStream(1, 2).NextUInt64());
        Assert.NotEqual(Xoshiro256.ForStream(1, 1).NextUInt64(), Xoshiro256.ForStream(2, 1).NextUInt64());
        Assert.Equal(Xoshiro256.ForStream(3, 4).NextUInt64(), Xoshiro256.ForStream(3, 4).NextUInt64());
    }
}
