using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>
/// <see cref="PairDistanceStats"/> against a direct computation: per pair the samples it sees (both markers
/// trusted, on the frames of its stripe), weighted as a plain mean until the memory is full and exponentially
/// (weight 1/memory for the newest) after; the sd from the weighted mean square; the all-time range.
/// </summary>
public sealed class PairDistanceStatsTests
{
    /// <summary>Markers on independent 3D random walks (constant step size per frame), some frames untrusted.</summary>
    private static (Vec3[][] Positions, bool[][] Trusted) RandomWalk(int markers, int frames, int seed, double untrustedFraction)
    {
        var rng = new Random(seed);
        var positions = new Vec3[frames][];
        var trusted = new bool[frames][];
        var current = new Vec3[markers];
        for (var m = 0; m < markers; m++)
        {
            current[m] = RandomGeometry.Vector(rng, 0.5);
        }
        for (var f = 0; f < frames; f++)
        {
            positions[f] = new Vec3[markers];
            trusted[f] = new bool[markers];
            for (var m = 0; m < markers; m++)
            {
                current[m] += RandomGeometry.Vector(rng, 0.003);
                var isTrusted = rng.NextDouble() >= untrustedFraction;
                trusted[f][m] = isTrusted;
                // An untrusted marker's position is garbage: it must not reach any statistic.
                positions[f][m] = isTrusted ? current[m] : current[m] + new Vec3(5, -7, 11);
            }
        }
        return (positions, trusted);
    }

    /// <summary>The pair index the stats use: pairs (i, j &gt; i) in row order.</summary>
    private static int PairIndex(int markers, int i, int j)
    {
        var p = 0;
        for (var a = 0; a < markers; a++)
        {
            for (var b = a + 1; b < markers; b++, p++)
            {
                if (a == i && b == j)
                {
                    return p;
                }
            }
        }
        throw new ArgumentOutOfRangeException(nameof(j));
    }

    /// <summary>Weighted mean and mean square of the samples: 1/n each while n &lt;= memory; beyond, the first
    /// <paramref name="memory"/> samples share (1/M)(1-1/M)^(n-M) and sample k &gt; M has (1/M)(1-1/M)^(n-k).</summary>
    private static (double Mean, double MeanSquare) Weighted(List<double> samples, int memory)
    {
        var n = samples.Count;
        double mean = 0, meanSquare = 0;
        for (var k = 1; k <= n; k++)
        {
            double w;
            if (n <= memory)
            {
                w = 1.0 / n;
            }
            else
            {
                var alpha = 1.0 / memory;
                w = k <= memory ? alpha * Math.Pow(1 - alpha, n - memory) : alpha * Math.Pow(1 - alpha, n - k);
            }
            var d = samples[k - 1];
            mean += w * d;
            meanSquare += w * d * d;
        }
        return (mean, meanSquare);
    }

    [Theory]
    [InlineData(5, 120.0, 1.0, 120.0, 100, 1, 0.0)] // one stripe, within the memory (plain mean)
    [InlineData(5, 120.0, 1.0, 120.0, 400, 2, 0.0)] // one stripe, past the memory (exponential)
    [InlineData(6, 120.0, 1.0, 30.0, 600, 3, 0.0)] // four stripes
    [InlineData(7, 240.0, 0.5, 40.0, 900, 4, 0.15)] // six stripes, untrusted frames
    [InlineData(4, 100.0, 2.0, 30.0, 700, 5, 0.3)] // three stripes (100/30 rounds to 3), many untrusted frames
    public void Update_RandomWalk_MatchesDirectComputation(int markers, double rateHz, double windowSeconds, double sampleHz, int frames, int seed, double untrustedFraction)
    {
        var stats = new PairDistanceStats(markers, rateHz, windowSeconds, sampleHz);
        var stripes = Math.Max(1, (int)Math.Round(rateHz / sampleHz));
        var memory = Math.Max(1, (int)Math.Round(windowSeconds * rateHz / stripes));
        Assert.Equal(Math.Max(3, memory / 4), stats.MinSamples);
        var (positions, trusted) = RandomWalk(markers, frames, seed, untrustedFraction);
        var samples = new List<double>[markers, markers];
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                samples[i, j] = [];
            }
        }
        for (var f = 0; f < frames; f++)
        {
            stats.Update(positions[f], trusted[f]);
            for (var i = 0; i < markers; i++)
            {
                for (var j = i + 1; j < markers; j++)
                {
                    if (PairIndex(markers, i, j) % stripes == f % stripes && trusted[f][i] && trusted[f][j])
                    {
                        samples[i, j].Add((positions[f][j] - positions[f][i]).Length);
                    }
                }
            }
        }
        var checkedPairs = 0;
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                var s = samples[i, j];
                var label = string.Create(CultureInfo.InvariantCulture, $"pair ({i},{j}), {s.Count} samples");
                Assert.Equal(Math.Min(s.Count, memory), stats.Count(i, j));
                Assert.Equal(stats.Count(i, j), stats.Count(j, i));
                if (s.Count < stats.MinSamples)
                {
                    Assert.True(double.IsNaN(stats.Sd(i, j)), label);
                    Assert.True(double.IsNaN(stats.Mean(i, j)), label);
                    Assert.False(stats.TryRange(i, j, out _, out _), label);
                    continue;
                }
                checkedPairs++;
                var (mean, meanSquare) = Weighted(s, memory);
                var sd = Math.Sqrt(Math.Max(0, meanSquare - (mean * mean)));
                Assert.True(Math.Abs(stats.Mean(i, j) - mean) < 1e-10, $"{label}: mean {stats.Mean(i, j)} against {mean}");
                Assert.True(Math.Abs(stats.Sd(i, j) - sd) < 1e-6 * Math.Max(sd, 1e-3), $"{label}: sd {stats.Sd(i, j)} against {sd}");
                Assert.Equal(stats.Sd(i, j), stats.Sd(j, i));
                Assert.True(stats.TryRange(j, i, out var min, out var max), label);
                Assert.Equal(s.Min(), min);
                Assert.Equal(s.Max(), max);
            }
        }
        Assert.True(checkedPairs >= markers, $"only {checkedPairs} pairs had enough samples");
    }

    [Fact]
    public void Update_FramesWithAMarkerUntrusted_LeaveItsPairsUnchanged_AndUpdateTheOthers()
    {
        const int markers = 5;
        var stats = new PairDistanceStats(markers, 120, 1.0, 30);
        var (positions, _) = RandomWalk(markers, 400, 11, 0);
        var all = new bool[markers];
        Array.Fill(all, true);
        for (var f = 0; f < 200; f++)
        {
            stats.Update(positions[f], all);
        }
        var without2 = (bool[])all.Clone();
        without2[2] = false;
        var before = Snapshot(stats, markers);
        for (var f = 200; f < 400; f++)
        {
            // Marker 2 untrusted, and somewhere absurd: nothing of it may count.
            var frame = (Vec3[])positions[f].Clone();
            frame[2] = new Vec3(100, 100, 100);
            stats.Update(frame, without2);
        }
        var after = Snapshot(stats, markers);
        var othersChanged = 0;
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                if (i == 2 || j == 2)
                {
                    Assert.Equal(before[i, j], after[i, j]);
                }
                else if (before[i, j] != after[i, j])
                {
                    othersChanged++;
                }
            }
        }
        Assert.Equal(6, othersChanged); // every pair of the four trusted markers
    }

    private static (int Count, double Mean, double Sd, double Min, double Max)[,] Snapshot(PairDistanceStats stats, int markers)
    {
        var result = new (int, double, double, double, double)[markers, markers];
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                stats.TryRange(i, j, out var min, out var max);
                result[i, j] = (stats.Count(i, j), stats.Mean(i, j), stats.Sd(i, j), min, max);
            }
        }
        return result;
    }

    [Fact]
    public void Sd_IsNaNUntilMinSamples_ThenFinite()
    {
        // One stripe, memory 120, MinSamples 30.
        var stats = new PairDistanceStats(3, 120, 1.0, 120);
        Assert.Equal(30, stats.MinSamples);
        var trusted = new[] { true, true, true };
        var rng = new Random(3);
        for (var c = 1; c <= 40; c++)
        {
            Vec3[] positions = [Vec3.Zero, new Vec3(0.1 + (0.001 * RandomGeometry.Normal(rng)), 0, 0), new Vec3(0, 0.2, 0)];
            stats.Update(positions, trusted);
            Assert.Equal(c, stats.Count(0, 1));
            if (c < stats.MinSamples)
            {
                Assert.True(double.IsNaN(stats.Sd(0, 1)), string.Create(CultureInfo.InvariantCulture, $"sample {c}"));
                Assert.True(double.IsNaN(stats.Mean(0, 1)));
                Assert.False(stats.TryRange(0, 1, out var min, out var max));
                Assert.True(double.IsNaN(min) && double.IsNaN(max));
            }
            else
            {
                Assert.True(stats.Sd(0, 1) > 0 && stats.Sd(0, 1) < 0.003, string.Create(CultureInfo.InvariantCulture, $"sample {c}: sd {stats.Sd(0, 1)}"));
                Assert.True(Math.Abs(stats.Mean(0, 1) - 0.1) < 0.001);
                // A constant distance has no spread.
                Assert.True(stats.Sd(0, 2) < 1e-7, string.Create(CultureInfo.InvariantCulture, $"constant pair sd {stats.Sd(0, 2)}"));
                Assert.True(stats.TryRange(0, 1, out _, out _));
            }
        }
        // A marker with itself is no pair.
        Assert.True(double.IsNaN(stats.Sd(1, 1)));
        Assert.True(double.IsNaN(stats.Mean(1, 1)));
        Assert.Equal(0, stats.Count(1, 1));
        Assert.False(stats.TryRange(1, 1, out _, out _));
    }

    [Fact]
    public void Reset_ForgetsEverything_AndBehavesAsNew()
    {
        const int markers = 5;
        var (positions, trusted) = RandomWalk(markers, 700, 21, 0.1);
        var used = new PairDistanceStats(markers, 120, 1.0, 30);
        // Before the reset: far larger distances (so a remembered min/max or mean would show), and an odd
        // number of updates (so a stripe not set back would show).
        for (var f = 0; f < 301; f++)
        {
            var scaled = new Vec3[markers];
            for (var m = 0; m < markers; m++)
            {
                scaled[m] = positions[f][m] * 10;
            }
            used.Update(scaled, trusted[f]);
        }
        Assert.True(used.TryRange(0, 1, out _, out _));
        used.Reset();
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                Assert.Equal(0, used.Count(i, j));
                Assert.True(double.IsNaN(used.Sd(i, j)));
                Assert.True(double.IsNaN(used.Mean(i, j)));
                Assert.False(used.TryRange(i, j, out _, out _));
            }
        }
        var fresh = new PairDistanceStats(markers, 120, 1.0, 30);
        for (var f = 301; f < 700; f++)
        {
            used.Update(positions[f], trusted[f]);
            fresh.Update(positions[f], trusted[f]);
        }
        for (var i = 0; i < markers; i++)
        {
            for (var j = i + 1; j < markers; j++)
            {
                Assert.Equal(fresh.Count(i, j), used.Count(i, j));
                Assert.Equal(fresh.Mean(i, j), used.Mean(i, j));
                Assert.Equal(fresh.Sd(i, j), used.Sd(i, j));
                Assert.True(fresh.TryRange(i, j, out var fmin, out var fmax));
                Assert.True(used.TryRange(i, j, out var umin, out var umax));
                Assert.Equal(fmin, umin);
                Assert.Equal(fmax, umax);
            }
        }
    }
}
