using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Skeleton;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;
using MarkerRepair.Tests;
using Xunit.Abstractions;

namespace MarkerRepair.Core.Tests.Skeleton;

/// <summary>The relabel, rigid-body and skeleton stages inside a real <see cref="RepairSession"/>.</summary>
public sealed class BodyModelStagesTests(ITestOutputHelper output)
{
    private static readonly Lazy<Take> Clean = new(() => CalibratedFigure.Figure.MakeTake(seconds: 8, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 21));

    // The allocation test's frames: 400 + 7 x 200 = 1800 of them (15 s).
    private static readonly Lazy<Take> Long = new(() => CalibratedFigure.Figure.MakeTake(seconds: 15, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0, seed: 21));

    // The session's default feeds stage estimates back into the filter as measurements, which then makes the
    // filter's prediction look more certain than the stage and win the fusion while it drifts (see the report):
    // these tests run the stages with that feedback off.
    private static readonly RepairOptions Options = RepairOptions.Default with { FeedStageEstimatesToFilter = false };

    private static RepairResult Repair(Take input) =>
        TakeRepairer.Repair(input, Options, null, BodyModelStages.ForTake(CalibratedFigure.Model));

    [Fact]
    public void Repair_CleanTake_PassesEverySampleThroughUnchanged()
    {
        var take = Clean.Value;
        var result = Repair(take);
        var changed = 0;
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (take.Positions[i] != result.Output.Positions[i])
            {
                changed++;
            }
        }
        Assert.Equal(0, changed);
        Assert.DoesNotContain(result.Events, e => e.Kind == RepairEventKind.StageRejected);
    }

    [Fact]
    public void Repair_Spikes_AreRejectedAndReplacedFromTheTemplate()
    {
        var take = Clean.Value;
        var corrupted = take.Clone();
        var rng = new Random(5);
        var spiked = new List<(int Frame, int Marker)>();
        for (var k = 0; k < 20; k++)
        {
            var marker = rng.Next(take.MarkerCount);
            var start = 300 + k * 30;
            var offset = RandomDirection(rng) * (0.03 + 0.12 * rng.NextDouble());
            for (var f = start; f < start + 1 + rng.Next(10); f++)
            {
                corrupted.Set(f, marker, take.Get(f, marker) + offset);
                spiked.Add((f, marker));
            }
        }
        var result = Repair(corrupted);
        var rmse = Rmse(spiked.Select(x => (result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))));
        output.WriteLine($"spikes: RMSE {rmse * 1000:F2} mm over {spiked.Count} samples");
        foreach (var x in spiked.OrderByDescending(x => Err(result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))).Take(5))
        {
            output.WriteLine($"  {take.MarkerNames[x.Marker]} frame {x.Frame}: {Err(result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker)) * 1000:F1} mm {result.Output.Provenance![x.Frame * take.MarkerCount + x.Marker]}");
        }
        Assert.True(rmse < 0.003, $"spike RMSE {rmse * 1000:F2} mm");
    }

    [Fact]
    public void Repair_SingleMarkerGap_IsFilledFromItsSegment()
    {
        var take = Clean.Value;
        var gappy = take.Clone();
        var hidden = new List<(int Frame, int Marker)>();
        for (var m = 0; m < take.MarkerCount; m += 3)
        {
            for (var f = 240 + m * 5; f < 240 + m * 5 + 240; f++)
            {
                gappy.Set(f, m, Vec3.Missing);
                hidden.Add((f, m));
            }
        }
        var result = Repair(gappy);
        var rmse = Rmse(hidden.Select(x => (result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))));
        output.WriteLine($"single-marker 2 s gaps: RMSE {rmse * 1000:F2} mm over {hidden.Count} samples");
        foreach (var x in hidden.OrderByDescending(x => Err(result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))).Take(8))
        {
            output.WriteLine($"  {take.MarkerNames[x.Marker]} frame {x.Frame}: {Err(result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker)) * 1000:F1} mm {result.Output.Provenance![x.Frame * take.MarkerCount + x.Marker]}");
        }
        Assert.True(rmse < 0.005, $"RMSE {rmse * 1000:F2} mm");
        Assert.Contains(hidden, x => result.Output.Provenance![x.Frame * take.MarkerCount + x.Marker] == SampleProvenance.RigidBody);
    }

    [Theory]
    [InlineData("RShank", 0.040)]
    [InlineData("Pelvis", 0.010)]
    [InlineData("LUArm", 0.060)]
    public void Repair_FullyHiddenSegment_IsRebuiltByTheSkeleton(string segment, double maxRmseMetres)
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var markers = model.Segments[model.IndexOfSegment(segment)].Markers.Select(m => take.IndexOf(m.Name)).ToArray();
        var gappy = take.Clone();
        var hidden = new List<(int Frame, int Marker)>();
        foreach (var m in markers)
        {
            for (var f = 300; f < 540; f++)
            {
                gappy.Set(f, m, Vec3.Missing);
                hidden.Add((f, m));
            }
        }
        var result = Repair(gappy);
        var rmse = Rmse(hidden.Select(x => (result.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))));
        var filterOnly = TakeRepairer.Repair(gappy, Options);
        var filterRmse = Rmse(hidden.Select(x => (filterOnly.Output.Get(x.Frame, x.Marker), take.Get(x.Frame, x.Marker))));
        var skeleton = hidden.Count(x => result.Output.Provenance![x.Frame * take.MarkerCount + x.Marker] == SampleProvenance.Skeleton);
        output.WriteLine($"{segment} hidden 2 s: RMSE {rmse * 1000:F1} mm (filter alone {filterRmse * 1000:F1} mm), {skeleton} of {hidden.Count} samples from the skeleton");
        Assert.True(rmse < maxRmseMetres, $"RMSE {rmse * 1000:F1} mm");
        Assert.True(rmse < 0.5 * filterRmse);
        Assert.True(skeleton > hidden.Count / 2);
    }

    [Fact]
    public void Session_ReturningAnonymousMarker_GetsItsLabelBack()
    {
        var take = Clean.Value;
        var model = CalibratedFigure.Model;
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default, BodyModelStages.Create(model, take.MarkerNames));
        var frame = session.CreateFrame(8);
        var a = take.IndexOf("LThigh2");
        var b = take.IndexOf("LThigh3");
        var relabelled = 0;
        for (var f = 0; f < 400; f++)
        {
            frame.FrameNumber = f;
            frame.ClearAnonymous();
            for (var m = 0; m < take.MarkerCount; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            if (f >= 200)
            {
                // Occluded for 60 frames, then back as anonymous markers (b's first, as a tracker might).
                frame.SetMissing(a);
                frame.SetMissing(b);
                if (f >= 260)
                {
                    frame.TryAddAnonymous(take.Get(f, b), 1001);
                    frame.TryAddAnonymous(take.Get(f, a), 1002);
                    frame.TryAddAnonymous(new Vec3(5, 5, 5), 1003); // a stray reflection
                }
            }
            session.Process(frame);
            if (f >= 260)
            {
                Assert.Equal(SampleProvenance.Relabelled, frame.Provenance[a]);
                Assert.Equal(SampleProvenance.Relabelled, frame.Provenance[b]);
                Assert.Equal(take.Get(f, a), frame.Positions[a]);
                Assert.Equal(take.Get(f, b), frame.Positions[b]);
                Assert.Equal(1, frame.AnonymousCount);
                Assert.Equal(1003, frame.AnonymousIds[0]);
                relabelled++;
            }
        }
        Assert.Equal(140, relabelled);
    }

    [Fact]
    public void Session_WithAllStages_AllocatesNothingPerFrame()
    {
        var take = Long.Value;
        var model = CalibratedFigure.Model;
        var stages = BodyModelStages.Create(model, take.MarkerNames);
        var session = new RepairSession(take.MarkerNames, take.FrameRateHz, RepairOptions.Default, stages);
        var frame = session.CreateFrame(8);
        var shank = model.Segments[model.IndexOfSegment("RShank")].Markers.Select(m => take.IndexOf(m.Name)).ToArray();
        void Run(int f)
        {
            frame.FrameNumber = f;
            frame.ClearAnonymous();
            for (var m = 0; m < take.MarkerCount; m++)
            {
                frame.SetMeasured(m, take.Get(f, m));
            }
            if (f % 200 > 100)
            {
                foreach (var m in shank)
                {
                    frame.SetMissing(m);
                }
                frame.SetMissing(take.IndexOf("Head1"));
                if (f % 200 > 150)
                {
                    frame.TryAddAnonymous(take.Get(f, take.IndexOf("Head1")));
                }
            }
            session.Process(frame);
        }
        for (var f = 0; f < 400; f++)
        {
            Run(f);
        }
        // The session must see increasing frame numbers, so each probe run goes on where the last one stopped:
        // 200 frames, one whole cycle of the gap pattern (f % 200), so every run does the same work.
        var next = 400;
        var allocated = AllocationProbe.Least(() =>
        {
            for (var end = next + 200; next < end; next++)
            {
                Run(next);
            }
        });
        Assert.Equal(0, allocated);
        var rigid = (RigidBodyStage)stages[1];
        Assert.Equal(13, rigid.SegmentNames.Count);
        Assert.True(rigid.Tracked.ToArray().Count(t => t) >= 12);
        Assert.True(((SkeletonStage)stages[2]).Poses.ToArray().All(p => p.IsValid));
    }

    [Fact]
    public void Repair_Realtime_IsCausal_WithAllStages()
    {
        var take = Clean.Value;
        var gappy = take.Clone();
        var shank = CalibratedFigure.Model.Segments[CalibratedFigure.Model.IndexOfSegment("LShank")].Markers.Select(m => take.IndexOf(m.Name)).ToArray();
        for (var f = 200; f < 400; f++)
        {
            foreach (var m in shank)
            {
                gappy.Set(f, m, Vec3.Missing);
            }
        }
        var whole = Repair(gappy);
        var prefix = new Take(take.FrameRateHz, take.FirstFrame, take.MarkerNames, 300);
        Array.Copy(gappy.Positions, prefix.Positions, prefix.Positions.Length);
        var part = Repair(prefix);
        for (var i = 0; i < prefix.Positions.Length; i++)
        {
            Assert.Equal(whole.Output.Positions[i], part.Output.Positions[i]);
        }
    }

    private static double Err(Vec3 e, Vec3 t) => e.IsValid ? (e - t).Length : 1.0;

    private static Vec3 RandomDirection(Random rng) => Tests.Rigid.RandomGeometry.Vector(rng, 1).Normalized();

    private static double Rmse(IEnumerable<(Vec3 Estimate, Vec3 Truth)> pairs)
    {
        double sum = 0;
        var n = 0;
        foreach (var (e, t) in pairs)
        {
            sum += e.IsValid ? (e - t).LengthSquared : 1.0; // a missing estimate counts as 1 m
            n++;
        }
        return Math.Sqrt(sum / n);
    }
}
