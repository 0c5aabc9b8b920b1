using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Pipeline;

public sealed class TakeRepairerTests
{
    private static (Take Truth, Take Corrupted) Scenario(double rate, int seconds, int seed)
    {
        var truth = SyntheticMotion.Truth(41, (int)(rate * seconds), rate, seed);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, seed + 1);
        Corruption.Spikes(take, 20, seed + 2);
        for (var m = 0; m < 41; m += 4)
        {
            Corruption.Gap(take, m, (int)(2.5 * rate) + 23 * m, 6 + 5 * m);
        }
        Corruption.Swap(take, 7, Corruption.Nearest(truth, 7, (int)(4 * rate)), (int)(4 * rate), 30);
        return (truth, take);
    }

    private static bool SameBits(Vec3 a, Vec3 b) =>
        BitConverter.DoubleToInt64Bits(a.X) == BitConverter.DoubleToInt64Bits(b.X)
        && BitConverter.DoubleToInt64Bits(a.Y) == BitConverter.DoubleToInt64Bits(b.Y)
        && BitConverter.DoubleToInt64Bits(a.Z) == BitConverter.DoubleToInt64Bits(b.Z);

    [Theory]
    [InlineData(50.0, RepairMode.Realtime)]
    [InlineData(120.0, RepairMode.Realtime)]
    [InlineData(120.0, RepairMode.Offline)]
    public void Repair_CleanTake_PassesEverySampleThroughBitIdentical(double rate, RepairMode mode)
    {
        var take = SyntheticMotion.WithNoise(SyntheticMotion.Truth(41, (int)(rate * 30), rate, 21), 0.0005, 22);
        var result = TakeRepairer.Repair(take, RepairOptions.Default with { Mode = mode });
        for (var i = 0; i < take.Positions.Length; i++)
        {
            Assert.True(SameBits(take.Positions[i], result.Output.Positions[i]), $"sample {i} changed");
            Assert.Equal(SampleProvenance.Measured, result.Output.Provenance![i]);
        }
        Assert.Equal(take.Positions.Length, result.Totals.Measured);
        Assert.Empty(result.Events);
    }

    [Fact]
    public void Repair_CorruptedTake_LeavesTheCleanSamplesAroundTheCorruptionUnchanged()
    {
        var (truth, take) = Scenario(120, 20, 30);
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        var changed = 0;
        var clean = 0;
        for (var i = 0; i < take.Positions.Length; i++)
        {
            // Clean: measured and within 3 mm of the truth (noise is 0.5 mm).
            if (!take.Positions[i].IsValid || Vec3.Distance(take.Positions[i], truth.Positions[i]) > 0.003)
            {
                continue;
            }
            clean++;
            if (!SameBits(take.Positions[i], result.Output.Positions[i]))
            {
                changed++;
            }
        }
        // Realtime can only replace the first frame of a real fast move, and only when it looked like a jump.
        Assert.True(changed <= clean / 2000, $"{changed} of {clean} clean samples changed");
    }

    [Fact]
    public void Repair_Spikes_AreCorrectedToUnder25MmAt120Hz()
    {
        var truth = SyntheticMotion.Truth(41, 120 * 40, 120, 40);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 41);
        var mask = Corruption.Spikes(take, 150, 42);
        var raw = Corruption.RmseMm(take, truth, mask);
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        var repaired = Corruption.RmseMm(result.Output, truth, mask);
        Assert.InRange(raw, 60, 120);
        Assert.True(repaired < 25, $"spike RMSE {repaired:F1} mm (raw {raw:F1} mm)");
        var caught = 0;
        var total = 0;
        for (var i = 0; i < mask.Length; i++)
        {
            if (mask[i])
            {
                total++;
                caught += result.Output.Provenance![i] == SampleProvenance.Corrected ? 1 : 0;
            }
        }
        Assert.True(caught >= 0.9 * total, $"{caught} of {total} spiked samples caught");
    }

    [Theory]
    [InlineData(120.0)]
    [InlineData(100.0)]
    public void Repair_Swap_IsUndone(double rate)
    {
        var truth = SyntheticMotion.Truth(41, (int)(rate * 20), rate, 50);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 51);
        var start = (int)(5 * rate);
        var a = 11;
        var b = Corruption.Nearest(truth, a, start);
        Corruption.Swap(take, a, b, start, 60);
        var mask = new bool[take.Positions.Length];
        for (var f = start; f < start + 60; f++)
        {
            mask[f * 41 + a] = true;
            mask[f * 41 + b] = true;
        }
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        Assert.True(Corruption.RmseMm(result.Output, truth, mask) < 10);
        var first = Math.Min(a, b);
        Assert.Contains(new RepairEvent(RepairEventKind.SwapStart, first, take.FirstFrame + start, Math.Max(a, b), 0), result.Events);
        Assert.Contains(new RepairEvent(RepairEventKind.SwapEnd, first, take.FirstFrame + start + 60, Math.Max(a, b), 60), result.Events);
        // Swapped back: real measurements, marked corrected.
        Assert.Equal(SampleProvenance.Corrected, result.Output.Provenance![(start + 10) * 41 + a]);
        Assert.Equal(take.Get(start + 10, b), result.Output.Get(start + 10, a));
    }

    [Fact]
    public void Repair_Realtime_IsCausal_TruncatedTakesGiveTheSamePrefix()
    {
        var (_, take) = Scenario(120, 12, 60);
        var full = TakeRepairer.Repair(take, RepairOptions.Default);
        foreach (var k in new[] { 1, 2, 37, 301, 500, 777, 1234, take.FrameCount - 1 })
        {
            var prefix = TakeRepairer.Repair(SyntheticMotion.Truncate(take, k), RepairOptions.Default);
            for (var i = 0; i < k * take.MarkerCount; i++)
            {
                Assert.True(SameBits(full.Output.Positions[i], prefix.Output.Positions[i]), $"k={k}: sample {i} differs");
                Assert.Equal(full.Output.Provenance![i], prefix.Output.Provenance![i]);
                Assert.Equal(BitConverter.SingleToInt32Bits(full.Output.Residuals![i]), BitConverter.SingleToInt32Bits(prefix.Output.Residuals![i]));
            }
            var fullEvents = full.Events.Where(e => e.FrameNumber < take.FirstFrame + k).ToList();
            Assert.Equal(fullEvents, prefix.Events);
        }
    }

    [Fact]
    public void Repair_Offline_FillsGapsBetterThanRealtimeAndKeepsMeasurements()
    {
        var truth = SyntheticMotion.Truth(41, 120 * 30, 120, 70);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 71);
        var mask = new bool[take.Positions.Length];
        for (var m = 0; m < 41; m++)
        {
            var start = 300 + 61 * m;
            Corruption.Gap(take, m, start, 30);
            for (var f = start; f < start + 30; f++)
            {
                mask[f * 41 + m] = true;
            }
        }
        var realtime = TakeRepairer.Repair(take, RepairOptions.Default);
        var offline = TakeRepairer.Repair(take, RepairOptions.Default with { Mode = RepairMode.Offline });
        var rt = Corruption.RmseMm(realtime.Output, truth, mask);
        var off = Corruption.RmseMm(offline.Output, truth, mask);
        Assert.True(off < rt / 3, $"offline {off:F1} mm, realtime {rt:F1} mm");
        Assert.Equal(RepairMode.Offline, offline.Mode);
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (take.Positions[i].IsValid)
            {
                Assert.True(SameBits(take.Positions[i], offline.Output.Positions[i]));
            }
            else
            {
                // The filter's smoothed estimate, or where more certain its blend with the reconstruction from the
                // other markers.
                Assert.Contains(offline.Output.Provenance![i], new[] { SampleProvenance.Predicted, SampleProvenance.Reconstructed });
                Assert.True(offline.Output.Residuals![i] > 0);
            }
        }
    }

    [Fact]
    public void Repair_Offline_ReplacesSpikesFromBothSides()
    {
        var truth = SyntheticMotion.Truth(41, 120 * 30, 120, 80);
        var take = SyntheticMotion.WithNoise(truth, 0.0005, 81);
        var mask = Corruption.Spikes(take, 100, 82);
        var realtime = Corruption.RmseMm(TakeRepairer.Repair(take, RepairOptions.Default).Output, truth, mask);
        var offline = Corruption.RmseMm(TakeRepairer.Repair(take, RepairOptions.Default with { Mode = RepairMode.Offline }).Output, truth, mask);
        Assert.True(offline <= realtime, $"offline {offline:F1} mm, realtime {realtime:F1} mm");
    }

    [Fact]
    public void Repair_CountsResidualsAndProvenance_AreConsistent()
    {
        var (_, take) = Scenario(120, 10, 90);
        var residuals = take.EnsureResiduals();
        for (var i = 0; i < residuals.Length; i++)
        {
            residuals[i] = take.Positions[i].IsValid ? 0.0004f : float.NaN;
        }
        var result = TakeRepairer.Repair(take, RepairOptions.Default);
        Assert.Equal(take.MarkerCount, result.Counts.Count);
        foreach (var c in result.Counts)
        {
            Assert.Equal(take.FrameCount, c.Total);
        }
        Assert.True(result.Totals.Filled > 0 && result.Totals.Corrected > 0);
        for (var i = 0; i < residuals.Length; i++)
        {
            var p = result.Output.Provenance![i];
            var r = result.Output.Residuals![i];
            switch (p)
            {
                case SampleProvenance.Measured:
                    Assert.Equal(0.0004f, r);
                    break;
                case SampleProvenance.Unavailable:
                    Assert.False(result.Output.Positions[i].IsValid);
                    Assert.True(float.IsNaN(r));
                    break;
                default:
                    Assert.True(result.Output.Positions[i].IsValid);
                    Assert.True(r > 0 && float.IsFinite(r));
                    break;
            }
        }
        Assert.Equal(take.MarkerNames, result.Output.MarkerNames);
        Assert.Equal(take.FrameCount, result.Output.FrameCount);
        Assert.NotSame(take, result.Output);
    }

    [Fact]
    public void Repair_ReportsProgressUpToOne()
    {
        var (_, take) = Scenario(120, 5, 95);
        var progress = new ListProgress();
        TakeRepairer.Repair(take, RepairOptions.Default with { Mode = RepairMode.Offline }, progress);
        Assert.True(progress.Values.Count > 10);
        Assert.Equal(1.0, progress.Values[^1]);
        for (var i = 1; i < progress.Values.Count; i++)
        {
            Assert.True(progress.Values[i] >= progress.Values[i - 1]);
        }
    }

    [Theory]
    [InlineData(RepairMode.Realtime)]
    [InlineData(RepairMode.Offline)]
    public void Repair_EmptyTake_GivesAnEmptyResult(RepairMode mode)
    {
        var take = new Take(120, 1, ["a", "b"], 0);
        var result = TakeRepairer.Repair(take, RepairOptions.Default with { Mode = mode });
        Assert.Equal(0, result.Output.FrameCount);
        Assert.Equal(0, result.Totals.Total);
        Assert.Equal(2, result.Counts.Count);
    }

    [Theory]
    [InlineData(0, RepairMode.Realtime)]
    [InlineData(0, RepairMode.Offline)]
    [InlineData(1, RepairMode.Realtime)]
    [InlineData(1, RepairMode.Offline)]
    [InlineData(2, RepairMode.Realtime)]
    [InlineData(2, RepairMode.Offline)]
    [InlineData(3, RepairMode.Realtime)]
    [InlineData(3, RepairMode.Offline)]
    [InlineData(4, RepairMode.Realtime)]
    public void Repair_TakesOfFewMarkers_WithTheCommandsStages_KeepEveryMeasurement(int markers, RepairMode mode)
    {
        // Fewer markers than the donor fill's four donors (its ranking ran past its table with two or three), and none at
        // all (a Motive export of rigid bodies only, which offline could not calibrate a model from).
        var names = Enumerable.Range(0, markers).Select(m => $"m{m}").ToArray();
        var take = new Take(100, 1, names, 600);
        for (var f = 0; f < take.FrameCount; f++)
        {
            for (var m = 0; m < markers; m++)
            {
                var a = (0.02 * f) + m;
                take.Set(f, m, new Vec3((0.1 * m) + (0.05 * Math.Sin(a)), 1.0 + (0.02 * m), 0.05 * Math.Cos(a)));
            }
        }
        if (markers > 0)
        {
            for (var f = 300; f < 320; f++)
            {
                take.Set(f, 0, Vec3.Missing);
            }
        }
        var input = take.Clone();
        var result = TakeRepairer.Repair(take, RepairOptions.Default with { Mode = mode }, null, RepairStages.ForTake(mode, null));
        Assert.Equal(input.FrameCount, result.Output.FrameCount);
        for (var i = 0; i < input.Positions.Length; i++)
        {
            if (input.Positions[i].IsValid)
            {
                Assert.Equal(input.Positions[i], result.Output.Positions[i]);
            }
        }
        if (markers > 0)
        {
            // The gap is bridged, by the filter at least.
            Assert.True(result.Output.Get(305, 0).IsValid);
        }
    }

    [Theory]
    [InlineData(nameof(RepairOptions.MaxGapFrames))]
    [InlineData(nameof(RepairOptions.MeasurementVarianceMm2))]
    [InlineData(nameof(RepairOptions.ReacquireFrames))]
    public void Repair_InvalidOptions_ThrowNamingTheProperty(string property)
    {
        var options = property switch
        {
            nameof(RepairOptions.MaxGapFrames) => RepairOptions.Default with { MaxGapFrames = -1 },
            nameof(RepairOptions.MeasurementVarianceMm2) => RepairOptions.Default with { MeasurementVarianceMm2 = double.NaN },
            _ => RepairOptions.Default with { ReacquireFrames = 1 },
        };
        var take = SyntheticMotion.Truth(2, 10, 100, 1);
        var e = Assert.Throws<ArgumentOutOfRangeException>(() => TakeRepairer.Repair(take, options));
        Assert.Equal(property, e.ParamName);
    }

    /// <summary>Records progress synchronously (Progress&lt;T&gt; would post to the thread pool).</summary>
    private sealed class ListProgress : IProgress<double>
    {
        public List<double> Values { get; } = [];

        public void Report(double value) => Values.Add(value);
    }

    [Fact]
    public void TheSmoothersUncertainty_OverAGap_IsScaledByTheInnovationsAroundIt_NeverShrunk()
    {
        // Two gaps (frames 10-14 and 40-44) in a 60-frame track; one-frame innovations of 12 (4 per axis) around the
        // first, 1.5 (below the model's 3) around the second.
        var series = new Vec3[60];
        Array.Fill(series, Vec3.Zero);
        for (var f = 10; f < 15; f++)
        {
            series[f] = Vec3.Missing;
        }
        for (var f = 40; f < 45; f++)
        {
            series[f] = Vec3.Missing;
        }
        var nis = Enumerable.Repeat(double.NaN, 60).ToArray();
        for (var f = 5; f < 20; f++)
        {
            nis[f] = f is >= 10 and < 15 ? double.NaN : 12;
        }
        for (var f = 35; f < 50; f++)
        {
            nis[f] = f is >= 40 and < 45 ? double.NaN : 1.5;
        }
        var sd = Enumerable.Repeat(0.01f, 60).ToArray();
        TakeRepairer.ScaleByLocalInnovations(series, nis, sd, window: 5);
        Assert.All(sd[10..15], v => Assert.Equal(0.02f, v, 6));
        Assert.All(sd[40..45], v => Assert.Equal(0.01f, v, 6));
        // Measured samples keep theirs.
        Assert.Equal(0.01f, sd[9]);
        Assert.Equal(0.01f, sd[30]);
    }
}
