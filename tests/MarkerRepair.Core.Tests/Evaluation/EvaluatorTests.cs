using System.Diagnostics;
using System.Text.Json;
using MarkerRepair.Core.Evaluation;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Core.Takes;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Evaluation;

public sealed class EvaluatorTests
{
    // A take shaped like the shared tennis serve: 50 Hz, 1092 frames (the synthetic figure has 41 markers).
    private static readonly Lazy<Take> Truth = new(() =>
        SyntheticCapture.Generate(new SynthOptions { Seconds = 21.84, RateHz = 50, Corrupt = false, Seed = 11 }).Truth);

    private static readonly EvaluationOptions Quick = new() { GapsFrames = [6, 30, 120], TrialsPerGap = 12 };

    private readonly ITestOutputHelper _output;

    public EvaluatorTests(ITestOutputHelper output) => _output = output;

    [Fact]
    public void OracleRepair_HasZeroError_NothingUnfilled_NoCleanSampleChanged()
    {
        var truth = Truth.Value;
        var report = Evaluator.Evaluate(truth, _ => truth.Clone(), Quick);
        var repairRows = report.Rows.Where(r => r.Method == "repair").ToList();
        Assert.Equal(3 * 3 + 2, repairRows.Count);
        foreach (var row in repairRows)
        {
            Assert.True(row.Samples > 0, $"{row.ScenarioName} {row.GapFrames}: no samples");
            Assert.Equal(0, row.RmseMm);
            Assert.Equal(0, row.P95Mm);
            Assert.Equal(0, row.UnfilledFraction);
            Assert.Equal(0, row.ChangedClean);
        }
        Assert.Equal(0, report.ChangedCleanSamples);
        Assert.True(report.CleanSamplesChecked > 0);
    }

    [Fact]
    public void ChangedClean_SplitsTheTakesOwnGlitches_FromChangesTheCorruptionCaused()
    {
        var truth = Truth.Value;
        // A "repair" that always moves one sample of the take (as a repair rejects a real glitch), and also moves
        // every clean sample of a marker in the frame after a hidden one (a change caused by the corruption).
        var glitch = 40 * truth.MarkerCount + 3;
        Take Repair(Take corrupted)
        {
            var output = truth.Clone();
            output.Positions[glitch] += new Vec3(0.01, 0, 0);
            for (var i = truth.MarkerCount; i < corrupted.Positions.Length; i++)
            {
                if (!corrupted.Positions[i - truth.MarkerCount].IsValid && corrupted.Positions[i].IsValid)
                {
                    output.Positions[i] += new Vec3(0, 0.01, 0);
                }
            }
            return output;
        }
        var report = Evaluator.Evaluate(truth, Repair, Quick with { Scenarios = [Scenario.Single] });
        var changed = report.ChangedCleanFor("repair");
        var own = report.ChangedCleanAlsoInCleanTakeFor("repair");
        _output.WriteLine($"changed {changed}, of which own glitch {own}");
        // The glitch is at frame 40 (0.8 s), inside the untouched first two seconds: never hidden, changed in every call.
        Assert.Equal(report.RepairCalls, own);
        Assert.True(changed > own, "the samples after each gap are changed by the corruption");
        Assert.Contains("of which " + own.ToString(System.Globalization.CultureInfo.InvariantCulture) + " are changed when the uncorrupted take is repaired too", report.ToTable(), StringComparison.Ordinal);
        using var json = JsonDocument.Parse(report.ToJson());
        Assert.Equal(own, json.RootElement.GetProperty("changedCleanAlsoInCleanTake").GetProperty("repair").GetInt64());
    }

    [Fact]
    public void ChangedClean_CountsApart_TheSamplesTheSourceHadInterpolated()
    {
        var truth = Truth.Value.Clone();
        var n = truth.MarkerCount;
        // Marker 3 at frame 40 (inside the untouched first two seconds) as the recording system's gap fill left it: on the
        // straight line between its neighbours. Marker 5 at frame 41, moved off that line by a fifth of a millimetre.
        truth.Positions[(40 * n) + 3] = (truth.Positions[(39 * n) + 3] + truth.Positions[(41 * n) + 3]) * 0.5;
        truth.Positions[(41 * n) + 5] = ((truth.Positions[(40 * n) + 5] + truth.Positions[(42 * n) + 5]) * 0.5) + new Vec3(0, 0.0002, 0);
        var found = SourceFilledSamples.Find(truth);
        Assert.True(found[(40 * n) + 3]);
        Assert.False(found[(41 * n) + 5]);
        Assert.Equal(1, found.Count(x => x));

        // A "repair" that moves both samples, but only when something was hidden: the uncorrupted take's repair lets them
        // be, so neither is the take's own glitch; one was a measurement, the other the source's fill.
        Take Repair(Take corrupted)
        {
            var output = FilledFromTruth(corrupted, truth);
            if (corrupted.Positions.Any(p => !p.IsValid))
            {
                output.Positions[(40 * n) + 3] += new Vec3(0.01, 0, 0);
                output.Positions[(41 * n) + 5] += new Vec3(0.01, 0, 0);
            }
            return output;
        }
        var report = Evaluator.Evaluate(truth, Repair, Quick with { Scenarios = [Scenario.Single] });
        var calls = report.RepairCalls;
        Assert.Equal(2L * calls, report.ChangedCleanFor("repair"));
        Assert.Equal(0, report.ChangedCleanAlsoInCleanTakeFor("repair"));
        Assert.Equal(calls, report.ChangedCleanSourceFilledFor("repair"));
        Assert.Equal(calls, report.ChangedCleanMeasurementsFor("repair"));
        Assert.Contains("leaving " + calls.ToString(System.Globalization.CultureInfo.InvariantCulture) + " measurements changed", report.ToTable(), StringComparison.Ordinal);
        using var json = JsonDocument.Parse(report.ToJson());
        Assert.Equal(calls, json.RootElement.GetProperty("changedCleanSourceFilled").GetProperty("repair").GetInt64());
    }

    [Fact]
    public void ChangedClean_ASourceFillTheCleanTakesRepairChangesToo_CountsAsTheTakesOwn_Once()
    {
        var truth = Truth.Value.Clone();
        var n = truth.MarkerCount;
        truth.Positions[(40 * n) + 3] = (truth.Positions[(39 * n) + 3] + truth.Positions[(41 * n) + 3]) * 0.5;
        // Moved in every call, the uncorrupted take's too: a glitch of the take's own, not also a source fill.
        Take Repair(Take corrupted)
        {
            var output = FilledFromTruth(corrupted, truth);
            output.Positions[(40 * n) + 3] += new Vec3(0.01, 0, 0);
            return output;
        }
        var report = Evaluator.Evaluate(truth, Repair, Quick with { Scenarios = [Scenario.Single] });
        Assert.Equal(report.RepairCalls, report.ChangedCleanFor("repair"));
        Assert.Equal(report.RepairCalls, report.ChangedCleanAlsoInCleanTakeFor("repair"));
        Assert.Equal(0, report.ChangedCleanSourceFilledFor("repair"));
        Assert.Equal(0, report.ChangedCleanMeasurementsFor("repair"));
    }

    [Fact]
    public void SourceFilled_IgnoresTheFirstAndLastFrames_AndSamplesBesideAGap()
    {
        var take = new Take(100, 0, ["a"], 6);
        for (var f = 0; f < take.FrameCount; f++)
        {
            take.Set(f, 0, new Vec3(0.01 * f, 1.0, 0.2)); // a straight line at 1 m/s: every inner sample is on it
        }
        take.Set(3, 0, Vec3.Missing);
        var found = SourceFilledSamples.Find(take);
        // Frame 1 has both neighbours; 2 and 4 have the gap beside them; 0 and 5 have only one neighbour.
        Assert.Equal([false, true, false, false, false, false], found);
    }

    /// <summary>A "repair" that fills every hidden sample of <paramref name="corrupted"/> with the truth exactly.</summary>
    private static Take FilledFromTruth(Take corrupted, Take truth)
    {
        var output = corrupted.Clone();
        for (var i = 0; i < output.Positions.Length; i++)
        {
            if (!output.Positions[i].IsValid)
            {
                output.Positions[i] = truth.Positions[i];
            }
        }
        return output;
    }

    [Fact]
    public void SourceFilled_FindsNothing_InANoisyTake_OrAMarkerAtRest()
    {
        Assert.DoesNotContain(true, SourceFilledSamples.Find(Truth.Value));
        var still = new Take(100, 0, ["a"], 50);
        for (var f = 0; f < still.FrameCount; f++)
        {
            still.Set(f, 0, new Vec3(0.1, 1.0, 0.2));
        }
        Assert.DoesNotContain(true, SourceFilledSamples.Find(still));
    }

    [Fact]
    public void IdentityRepair_LeavesGapsUnfilled_AndSpikesAtTheirInjectedSize()
    {
        var truth = Truth.Value;
        var report = Evaluator.Evaluate(truth, c => c, Quick);
        _output.WriteLine(report.ToTable());
        foreach (var row in report.Rows.Where(r => r.Method == "repair" && ScenarioNames.IsGap(r.Scenario)))
        {
            Assert.Equal(1.0, row.UnfilledFraction);
            Assert.True(double.IsNaN(row.RmseMm));
            Assert.Equal(0, row.ChangedClean);
        }
        var spike = report.Find(Scenario.Spike, 0, "repair")!;
        var spikeAsIs = report.Find(Scenario.Spike, 0, ReferenceNames.AsCorrupted)!;
        // Uniform magnitudes in [30, 150] mm: RMS sqrt((150^3 - 30^3) / (3 * 120)) = 96.4 mm, mean 90 mm.
        Assert.InRange(spike.RmseMm, 85, 108);
        Assert.InRange(spike.MeanMm, 78, 102);
        Assert.InRange(spike.P95Mm, 120, 150.5);
        Assert.Equal(spikeAsIs.RmseMm, spike.RmseMm, 9);
        Assert.Equal(spikeAsIs.Samples, spike.Samples);
        Assert.Equal(0, spike.UnfilledFraction);
        var swap = report.Find(Scenario.Swap, 0, "repair")!;
        Assert.Equal(report.Find(Scenario.Swap, 0, ReferenceNames.AsCorrupted)!.RmseMm, swap.RmseMm, 9);
        Assert.InRange(swap.MeanMm, 5, 150);
        Assert.Equal(0, report.ChangedCleanSamples);
    }

    [Fact]
    public void References_OnTheSameGaps_RankAsExpected()
    {
        var report = Evaluator.Evaluate(Truth.Value, c => c, Quick with { Scenarios = [Scenario.Single] });
        foreach (var gap in Quick.GapsFrames)
        {
            double Rmse(string method) => report.Find(Scenario.Single, gap, method)!.RmseMm;
            var hold = Rmse(ReferenceNames.HoldLast);
            var linear = Rmse(ReferenceNames.Linear);
            var pchip = Rmse(ReferenceNames.Pchip);
            Assert.True(linear < hold, $"gap {gap}: linear {linear:0.0} mm should beat hold-last {hold:0.0} mm");
            Assert.True(pchip < hold, $"gap {gap}: pchip {pchip:0.0} mm should beat hold-last {hold:0.0} mm");
            foreach (var method in new[] { ReferenceNames.HoldLast, ReferenceNames.ConstantVelocity, ReferenceNames.Linear, ReferenceNames.Pchip })
            {
                var row = report.Find(Scenario.Single, gap, method)!;
                Assert.Equal(0, row.UnfilledFraction);
                Assert.Null(row.ChangedClean);
                Assert.Equal(12 * gap, row.Samples);
                Assert.Equal(12, row.Trials);
            }
        }
        // Errors grow with the gap.
        Assert.True(report.Find(Scenario.Single, 120, ReferenceNames.Linear)!.RmseMm > report.Find(Scenario.Single, 6, ReferenceNames.Linear)!.RmseMm);
    }

    [Fact]
    public void References_AreExact_OnMarkersMovingInStraightLines()
    {
        var take = new Take(100, 0, ["a", "b", "c", "d"], 800);
        for (var f = 0; f < take.FrameCount; f++)
        {
            for (var m = 0; m < 4; m++)
            {
                take.Set(f, m, new Vec3(0.1 * m + 0.001 * f, 1 + 0.0005 * f * (m + 1), -0.002 * f));
            }
        }
        var report = Evaluator.Evaluate(take, c => c, new EvaluationOptions
        {
            Scenarios = [Scenario.Single, Scenario.Segment, Scenario.Multi],
            GapsFrames = [10, 50],
            TrialsPerGap = 6,
            Segments = [[0, 1], [2, 3]],
        });
        foreach (var method in new[] { ReferenceNames.ConstantVelocity, ReferenceNames.Linear, ReferenceNames.Pchip })
        {
            foreach (var row in report.Rows.Where(r => r.Method == method))
            {
                Assert.True(row.RmseMm < 1e-9, $"{method} on {row.ScenarioName} {row.GapFrames}: {row.RmseMm} mm");
            }
        }
        Assert.True(report.Find(Scenario.Single, 50, ReferenceNames.HoldLast)!.RmseMm > 10);
        Assert.Equal(["segment1", "segment2"], report.Segments!.Select(g => g.Name));
    }

    [Fact]
    public void SegmentScenario_HidesWholeGroups_MultiHidesThirtyPercent()
    {
        var truth = Truth.Value;
        var seen = new List<int>();
        var groups = MarkerGrouping.Resolve(truth);
        Take Inspect(Take c)
        {
            for (var f = 0; f < c.FrameCount; f++)
            {
                var hidden = 0;
                for (var m = 0; m < c.MarkerCount; m++)
                {
                    hidden += c.IsPresent(f, m) ? 0 : 1;
                }
                if (hidden > 0)
                {
                    seen.Add(hidden);
                }
            }
            return c;
        }
        Evaluator.Evaluate(truth, Inspect, new EvaluationOptions { Scenarios = [Scenario.Multi], GapsFrames = [20], TrialsPerGap = 5 });
        Assert.All(seen, h => Assert.Equal(12, h)); // round(0.3 * 41)
        Assert.Equal(5 * 20, seen.Count);
        seen.Clear();
        var report = Evaluator.Evaluate(truth, Inspect, new EvaluationOptions { Scenarios = [Scenario.Segment], GapsFrames = [20] });
        Assert.Equal(13, report.Segments!.Count);
        Assert.All(seen, h => Assert.InRange(h, 3, 4));
        Assert.Equal(report.Find(Scenario.Segment, 20, "repair")!.Trials * 20, seen.Count);
        Assert.Equal(groups.Select(g => g.Name), report.Segments.Select(g => g.Name));
    }

    [Fact]
    public void Trials_LeaveTheFirstSecondsUntouched_AndNeverOverlap()
    {
        var truth = Truth.Value;
        var firstCorrupted = int.MaxValue;
        var overlaps = 0;
        Take Inspect(Take c)
        {
            for (var f = 0; f < c.FrameCount; f++)
            {
                var hidden = 0;
                for (var m = 0; m < c.MarkerCount; m++)
                {
                    if (!c.Get(f, m).Equals(truth.Get(f, m)))
                    {
                        hidden++;
                        firstCorrupted = Math.Min(firstCorrupted, f);
                    }
                }
                overlaps += hidden > 1 ? 1 : 0;
            }
            return c;
        }
        Evaluator.Evaluate(truth, Inspect, new EvaluationOptions { Scenarios = [Scenario.Single, Scenario.Spike], GapsFrames = [6, 60] });
        Assert.True(firstCorrupted >= 100, $"corruption at frame {firstCorrupted}, inside the untouched 2 s");
        Assert.Equal(0, overlaps);
    }

    [Fact]
    public void ARepairThatMovesCleanSamples_IsCaught()
    {
        var truth = Truth.Value;
        var report = Evaluator.Evaluate(truth, c =>
        {
            c.Set(0, 0, c.Get(0, 0) + new Vec3(0.002, 0, 0)); // one clean sample moved 2 mm
            c.Set(1, 1, Vec3.Missing); // one clean sample emptied
            c.Set(2, 2, c.Get(2, 2) + new Vec3(0.0005, 0, 0)); // under the threshold
            return c;
        }, Quick with { Scenarios = [Scenario.Spike] });
        Assert.Equal(2 * report.RepairCalls, report.ChangedCleanSamples);
        Assert.Equal(report.ChangedCleanSamples, report.ChangedCleanFor("repair"));
    }

    [Fact]
    public void SeveralRepairs_AreScoredOnTheSameCorruptedTakes()
    {
        var truth = Truth.Value;
        var calls = new List<string>();
        var report = Evaluator.Evaluate(truth,
            [new NamedRepair("oracle", c => { calls.Add("o"); return truth.Clone(); }), new NamedRepair("identity", c => { calls.Add("i"); return c; })],
            Quick with { Scenarios = [Scenario.Spike, Scenario.Single], GapsFrames = [12] });
        Assert.Equal(["oracle", "identity"], report.Methods);
        // Each method also repairs the uncorrupted take once (to tell the take's own glitches apart).
        Assert.Equal(2 * report.RepairCalls + 2, calls.Count);
        Assert.Equal(0, report.Find(Scenario.Spike, 0, "oracle")!.RmseMm);
        Assert.Equal(report.Find(Scenario.Spike, 0, ReferenceNames.AsCorrupted)!.RmseMm, report.Find(Scenario.Spike, 0, "identity")!.RmseMm, 9);
        Assert.Equal(["oracle", "identity", ReferenceNames.AsCorrupted, ReferenceNames.HoldLast],
            report.Rows.Where(r => r.Scenario == Scenario.Spike).Select(r => r.Method));
        Assert.Equal(["oracle", "identity", ReferenceNames.HoldLast, ReferenceNames.ConstantVelocity, ReferenceNames.Linear, ReferenceNames.Pchip],
            report.Rows.Where(r => r.Scenario == Scenario.Single).Select(r => r.Method));
    }

    [Fact]
    public void SameSeed_SameReport_DifferentSeed_DifferentTrials()
    {
        var truth = Truth.Value;
        var a = Evaluator.Evaluate(truth, c => c, Quick with { Seed = 5 }).ToJson();
        var b = Evaluator.Evaluate(truth, c => c, Quick with { Seed = 5 }).ToJson();
        var c2 = Evaluator.Evaluate(truth, c => c, Quick with { Seed = 6 }).ToJson();
        Assert.Equal(a, b);
        Assert.NotEqual(a, c2);
    }

    [Fact]
    public void ARepairReturningAnotherShape_IsReported()
    {
        var truth = Truth.Value;
        var e = Assert.Throws<InvalidOperationException>(() =>
            Evaluator.Evaluate(truth, c => new Take(c.FrameRateHz, 0, c.MarkerNames, c.FrameCount - 1), Quick));
        Assert.Contains("1091 frames", e.Message, StringComparison.Ordinal);
        var names = truth.MarkerNames.ToArray();
        names[3] = "other";
        e = Assert.Throws<InvalidOperationException>(() =>
            Evaluator.Evaluate(truth, c => new Take(c.FrameRateHz, 0, names, c.FrameCount), Quick));
        Assert.Contains("'other'", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void BadOptions_AreRejected_NamingTheField()
    {
        var truth = Truth.Value;
        var e = Assert.Throws<ArgumentException>(() => Evaluator.Evaluate(truth, c => c, new EvaluationOptions { GapsFrames = [6, 0] }));
        Assert.Contains("GapsFrames[1]", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentException>(() => Evaluator.Evaluate(truth, c => c, new EvaluationOptions { Segments = [[0, 1], [2, 99]] }));
        Assert.Contains("Segments[1][1]", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentException>(() => Evaluator.Evaluate(truth, [new NamedRepair("linear", c => c)]));
        Assert.Contains("reference", e.Message, StringComparison.Ordinal);
        e = Assert.Throws<ArgumentException>(() => Evaluator.Evaluate(truth, c => c, new EvaluationOptions { UntouchedSeconds = -1 }));
        Assert.Contains("UntouchedSeconds", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void AGapLongerThanTheTake_IsSkippedWithANote()
    {
        var report = Evaluator.Evaluate(Truth.Value, c => c, new EvaluationOptions { Scenarios = [Scenario.Single], GapsFrames = [6, 2000], TrialsPerGap = 3 });
        var row = report.Find(Scenario.Single, 2000, "repair")!;
        Assert.Equal(0, row.Samples);
        Assert.Equal(0, row.Trials);
        Assert.True(double.IsNaN(row.UnfilledFraction));
        Assert.Contains(report.Notes, n => n.Contains("single 2000 frames", StringComparison.Ordinal));
        Assert.Equal(3, report.Find(Scenario.Single, 6, "repair")!.Trials);
    }

    [Fact]
    public void Report_JsonHasStablePropertyNames_AndTheTableLinesUp()
    {
        var report = Evaluator.Evaluate(Truth.Value, c => c, Quick with { Scenarios = [Scenario.Single, Scenario.Swap] });
        using var doc = JsonDocument.Parse(report.ToJson());
        var root = doc.RootElement;
        Assert.Equal(1, root.GetProperty("version").GetInt32());
        Assert.Equal(50, root.GetProperty("frameRateHz").GetDouble());
        Assert.Equal(1092, root.GetProperty("frames").GetInt32());
        Assert.Equal(41, root.GetProperty("markers").GetInt32());
        Assert.Equal(0, root.GetProperty("changedCleanSamples").GetInt64());
        Assert.Equal(JsonValueKind.Null, root.GetProperty("segments").ValueKind);
        var rows = root.GetProperty("rows");
        Assert.Equal(report.Rows.Count, rows.GetArrayLength());
        var first = rows[0];
        foreach (var name in new[] { "scenario", "gapFrames", "gapSeconds", "method", "rmseMm", "meanMm", "p95Mm", "samples", "unfilledFraction", "trials", "changedClean" })
        {
            Assert.True(first.TryGetProperty(name, out _), $"row property {name} missing");
        }
        Assert.Equal("single", first.GetProperty("scenario").GetString());
        Assert.Equal(JsonValueKind.Null, first.GetProperty("rmseMm").ValueKind); // identity: nothing filled
        Assert.Equal(0.12, first.GetProperty("gapSeconds").GetDouble(), 12);

        var lines = report.ToTable().Split('\n');
        Assert.StartsWith("scenario", lines[0], StringComparison.Ordinal);
        var width = lines[0].Length;
        for (var i = 2; i < 2 + report.Rows.Count; i++)
        {
            Assert.True(lines[i].Length <= width + 1);
            Assert.EndsWith(report.Rows[i - 2].ChangedClean?.ToString() ?? "-", lines[i], StringComparison.Ordinal);
        }
        Assert.Contains(lines, l => l.StartsWith("clean samples changed by more than 1 mm by repair: 0 of ", StringComparison.Ordinal));
    }

    [Fact]
    public void DefaultEvaluation_OnATennisServeSizedTake_IsFast()
    {
        var truth = Truth.Value;
        var frames = 0L;
        var sw = Stopwatch.StartNew();
        var report = Evaluator.Evaluate(truth, c =>
        {
            frames += c.FrameCount;
            return c;
        }, new EvaluationOptions());
        sw.Stop();
        var repairSeconds = frames * 5e-6;
        _output.WriteLine($"{report.RepairCalls} repair calls, {frames} frames repaired (at 5 us/frame: {repairSeconds:0.0} s); evaluator overhead {sw.Elapsed.TotalSeconds:0.00} s");
        _output.WriteLine(report.ToTable());
        Assert.True(sw.Elapsed.TotalSeconds + repairSeconds < 20, $"evaluation would take {sw.Elapsed.TotalSeconds + repairSeconds:0.0} s");
        Assert.Equal(5, report.Rows.Select(r => r.Scenario).Distinct().Count());
        Assert.Equal(3 * 6 * 5 + 2 * 3, report.Rows.Count);
    }

    [Fact]
    public void Progress_IsReportedUpToOne()
    {
        var values = new List<double>();
        Evaluator.Evaluate(Truth.Value, c => c, Quick with { Scenarios = [Scenario.Spike, Scenario.Single] }, new SyncProgress(values));
        Assert.Equal(1 + 3, values.Count);
        Assert.Equal(1.0, values[^1], 12);
        Assert.True(values.SequenceEqual(values.Order()));
    }

    private sealed class SyncProgress(List<double> values) : IProgress<double>
    {
        public void Report(double value) => values.Add(value);
    }
}
