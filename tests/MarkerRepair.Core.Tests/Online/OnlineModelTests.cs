using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Online;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;

namespace MarkerRepair.Core.Tests.Online;

public sealed class OnlineModelTests
{
    private static readonly Lazy<(Take Truth, Take Corrupted)> Walk = new(() =>
    {
        var figure = new ArticulatedFigure(seed: 3);
        var truth = figure.MakeTake(seconds: 9, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 4);
        var take = truth.Clone();
        // One marker of each of three segments hidden for a second, late in the take (after several calibrations).
        foreach (var (marker, start) in new[] { (0, 700), (5, 760), (10, 820) })
        {
            for (var f = start; f < start + 120; f++)
            {
                take.Set(f, marker, Vec3.Missing);
            }
        }
        return (truth, take);
    });

    private static bool SameBits(Vec3 a, Vec3 b) =>
        BitConverter.DoubleToInt64Bits(a.X) == BitConverter.DoubleToInt64Bits(b.X)
        && BitConverter.DoubleToInt64Bits(a.Y) == BitConverter.DoubleToInt64Bits(b.Y)
        && BitConverter.DoubleToInt64Bits(a.Z) == BitConverter.DoubleToInt64Bits(b.Z);

    private static Take Truncate(Take take, int frames)
    {
        var t = new Take(take.FrameRateHz, take.FirstFrame, take.MarkerNames, frames);
        Array.Copy(take.Positions, t.Positions, frames * take.MarkerCount);
        return t;
    }

    private static RepairResult RepairOnline(Take take) =>
        TakeRepairer.Repair(take, RepairOptions.Default, null, RepairStages.ForTake(RepairMode.Realtime, null));

    private static double Rmse(Take truth, Take output, Take corrupted)
    {
        double sum = 0;
        var count = 0;
        for (var i = 0; i < truth.Positions.Length; i++)
        {
            if (!corrupted.Positions[i].IsValid)
            {
                var e = output.Positions[i];
                sum += e.IsValid ? (e - truth.Positions[i]).LengthSquared : 1.0;
                count++;
            }
        }
        return Math.Sqrt(sum / count);
    }

    [Fact]
    public void Realtime_WithTheModelLearnedOnline_IsCausal_TruncatedTakesGiveTheSamePrefix()
    {
        var take = Walk.Value.Corrupted;
        var full = RepairOnline(take);
        // Around the calibration points (240, 480, 960 frames) and inside the gaps.
        foreach (var k in new[] { 239, 241, 481, 760, 1000 })
        {
            var prefix = RepairOnline(Truncate(take, k));
            for (var i = 0; i < k * take.MarkerCount; i++)
            {
                Assert.True(SameBits(full.Output.Positions[i], prefix.Output.Positions[i]), $"k={k}: sample {i} differs");
                Assert.Equal(full.Output.Provenance![i], prefix.Output.Provenance![i]);
            }
        }
    }

    [Fact]
    public void Realtime_WithoutAModel_LearnsOneAndFillsLongGapsFromIt()
    {
        var (truth, take) = Walk.Value;
        var online = RepairOnline(take);
        var filterOnly = TakeRepairer.Repair(take, RepairOptions.Default);
        var onlineRmse = Rmse(truth, online.Output, take);
        var filterRmse = Rmse(truth, filterOnly.Output, take);
        Assert.True(onlineRmse < 0.015, $"online-model RMSE {onlineRmse * 1000:F1} mm");
        Assert.True(onlineRmse < 0.25 * filterRmse, $"online {onlineRmse * 1000:F1} mm against filter alone {filterRmse * 1000:F1} mm");
        var rigid = 0;
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (!take.Positions[i].IsValid && online.Output.Provenance![i] is SampleProvenance.RigidBody or SampleProvenance.Skeleton)
            {
                rigid++;
            }
        }
        Assert.True(rigid > 300, $"{rigid} of 360 hidden samples from the learned model");
    }

    [Fact]
    public void Realtime_WithoutAModel_IsDeterministic_AndPassesCleanSamplesThrough()
    {
        var take = Walk.Value.Corrupted;
        var a = RepairOnline(take);
        var b = RepairOnline(take);
        for (var i = 0; i < take.Positions.Length; i++)
        {
            Assert.True(SameBits(a.Output.Positions[i], b.Output.Positions[i]), $"sample {i} differs between runs");
        }
        var changed = 0;
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (take.Positions[i].IsValid && (a.Output.Positions[i] - take.Positions[i]).Length > 0.001)
            {
                changed++;
            }
        }
        Assert.True(changed <= 5, $"{changed} clean samples changed by more than 1 mm");
    }

    [Fact]
    public void Learner_CalibratesOnADoublingSchedule_AndResets()
    {
        var take = Walk.Value.Truth;
        var learner = new OnlineModelLearner(take.MarkerNames, take.FrameRateHz, background: false);
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default, learner.Stages);
        var frame = session.CreateFrame(0);
        var n = take.MarkerCount;
        for (var f = 0; f < take.FrameCount; f++)
        {
            frame.FrameNumber = f;
            for (var m = 0; m < n; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            session.Process(frame);
            if (f == 238)
            {
                Assert.Null(learner.Model);
            }
        }
        // 2, 4 and 8 s of a 9 s take.
        Assert.Equal(3, learner.Calibrations);
        Assert.NotNull(learner.Model);
        Assert.True(learner.Model!.Segments.Count >= 2);
        session.Reset();
        Assert.Null(learner.Model);
        Assert.Equal(0, learner.Calibrations);
    }

    [Fact]
    public void RepairStages_GivesTheModelStagesAndTheDonorFillForEveryCase()
    {
        var names = Walk.Value.Truth.MarkerNames;
        foreach (var stages in new[] { RepairStages.ForLayout(names, 120, null), RepairStages.ForLayout(names, 120, CalibratedFigure.Model) })
        {
            // Relabel, rigid body, skeleton; then the donor fill, the offers' consistency test and the guard, once each.
            Assert.Equal(6, stages.Count);
            Assert.Single(stages.OfType<DonorFillStage>());
            Assert.Single(stages.OfType<OfferConsistencyStage>());
            Assert.Single(stages.OfType<DistanceGuardStage>());
            Assert.True(stages.ToList().IndexOf(stages.OfType<OfferConsistencyStage>().Single()) < stages.ToList().IndexOf(stages.OfType<DistanceGuardStage>().Single()));
            Assert.Equal(FrameStagePoint.Skeleton, stages[^1].Point);
        }
        Assert.NotNull(RepairStages.ForTake(RepairMode.Realtime, null));
        Assert.NotNull(RepairStages.ForTake(RepairMode.Offline, null));
        Assert.Throws<ArgumentOutOfRangeException>(() => RepairStages.ForLayout(names, 0, null));
    }

    [Fact]
    public void WithDonorFill_AddsTheFillTheConsistencyTestAndTheGuard_ExceptForAVeryLargeLayout()
    {
        IReadOnlyList<IFrameStage> none = [];
        Assert.Equal(3, RepairStages.WithDonorFill(none, 41, 120).Count);
        Assert.Same(none, RepairStages.WithDonorFill(none, RepairStages.MaxDonorFillMarkers + 1, 120));
    }

    [Fact]
    public void Offline_WithStages_IsAtLeastAsGoodAsRealtime()
    {
        var (truth, take) = Walk.Value;
        var model = CalibratedFigureModel(truth);
        var realtime = TakeRepairer.Repair(take, RepairOptions.Default, null, RepairStages.ForTake(RepairMode.Realtime, model));
        var offline = TakeRepairer.Repair(take, RepairOptions.Default with { Mode = RepairMode.Offline }, null, RepairStages.ForTake(RepairMode.Offline, model));
        var r = Rmse(truth, realtime.Output, take);
        var o = Rmse(truth, offline.Output, take);
        Assert.True(o <= r * 1.05, $"offline {o * 1000:F1} mm, realtime {r * 1000:F1} mm");
    }

    private static Core.Model.BodyModel CalibratedFigureModel(Take truth) => Core.Model.BodyModel.Calibrate(truth);
}
