using MarkerRepair.Core.Model;
using MarkerRepair.Core.Online;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// The one place that decides which stages (relabelling, rigid bodies, skeleton) run after the filter, for
/// the CLI and the live relay.
/// <list type="bullet">
/// <item>With a body model: its stages, in either mode.</item>
/// <item>Realtime (and live) without one: the model is learned causally from the frames seen so far and
/// refined as the take goes on (first after 2 s, then at 4, 8, 16 s, ...).</item>
/// <item>Offline without one: the model is calibrated on the whole take.</item>
/// </list>
/// Beside them, always, the <see cref="DonorFillStage"/>: gap fills from the markers that have moved rigidly with
/// the hidden one, for markers no segment holds or whose segment is hidden too.
/// </summary>
public static class RepairStages
{
    /// <summary>The stage factory for <see cref="TakeRepairer.Repair"/>. Replay is deterministic: online
    /// calibration runs on the repairing thread at fixed frames, so every run gives the same output.</summary>
    /// <param name="mode">The repair mode.</param>
    /// <param name="model">A body model (markers matched to the take's by label), or null to learn one.</param>
    public static Func<Take, IReadOnlyList<IFrameStage>>? ForTake(RepairMode mode, BodyModel? model)
    {
        if (model is not null || mode == RepairMode.Offline)
        {
            var modelStages = BodyModelStages.ForTake(model);
            return take => WithDonorFill(modelStages(take), take.MarkerCount, take.FrameRateHz);
        }
        return take => WithDonorFill(new OnlineModelLearner(take.MarkerNames, take.FrameRateHz, background: false).Stages, take.MarkerCount, take.FrameRateHz);
    }

    /// <summary>
    /// The stages for a live session of a marker layout: the model's, or without one a model learned online
    /// with calibration on a background thread (the stages swap in at the first frame after each calibration
    /// finishes, so the per-frame thread never waits for it).
    /// </summary>
    /// <param name="markerNames">The session's marker labels, in slot order.</param>
    /// <param name="frameRateHz">The source's frame rate, Hz (positive).</param>
    /// <param name="model">A body model, or null to learn one online.</param>
    /// <param name="learnUncovered">With a model that leaves three or more of the layout's markers out of its segments
    /// (a model built from a few Motive rigid bodies in a stream that also carries a suit), learn a model of those
    /// markers online and run it beside the given one (from the first frame the given one works alone).</param>
    public static IReadOnlyList<IFrameStage> ForLayout(IReadOnlyList<string> markerNames, double frameRateHz, BodyModel? model, bool learnUncovered = false)
    {
        ArgumentNullException.ThrowIfNull(markerNames);
        if (!(frameRateHz > 0) || !double.IsFinite(frameRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), frameRateHz, "frame rate must be positive and finite");
        }
        IReadOnlyList<IFrameStage> stages;
        if (model is null)
        {
            stages = new OnlineModelLearner(markerNames, frameRateHz, background: true).Stages;
        }
        else if (learnUncovered && Uncovered(model, markerNames) >= 3)
        {
            stages = new OnlineModelLearner(markerNames, frameRateHz, background: true, fixedModel: model).Stages;
        }
        else
        {
            stages = BodyModelStages.Create(model, markerNames);
        }
        return WithDonorFill(stages, markerNames.Count, frameRateHz);
    }

    /// <summary>Layouts larger than this get no donor fill (its memory grows with the square of the marker count).</summary>
    public const int MaxDonorFillMarkers = 1024;

    /// <summary>The stages with a <see cref="DonorFillStage"/> appended (it runs after the segment fits at
    /// <see cref="FrameStagePoint.RigidBody"/>; the fusion combines its estimates with the others' by their certainty) and its
    /// <see cref="DistanceGuardStage"/> (after the skeleton: estimates the body's reach rules out lose certainty); the
    /// stages unchanged for a layout of more than <see cref="MaxDonorFillMarkers"/> markers.</summary>
    public static IReadOnlyList<IFrameStage> WithDonorFill(IReadOnlyList<IFrameStage> stages, int markerCount, double frameRateHz, DonorFillOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(stages);
        if (markerCount > MaxDonorFillMarkers)
        {
            // Its per-marker snapshots and rankings are quadratic in the layout (24 MB at this size).
            return stages;
        }
        var list = new List<IFrameStage>(stages.Count + 2);
        list.AddRange(stages);
        var donors = new DonorFillStage(markerCount, frameRateHz, options);
        list.Add(donors);
        list.Add(new OfferConsistencyStage());
        list.Add(new DistanceGuardStage(donors));
        return list;
    }

    /// <summary>How many of the layout's markers no segment of <paramref name="model"/> holds.</summary>
    public static int Uncovered(BodyModel model, IReadOnlyList<string> markerNames)
    {
        ArgumentNullException.ThrowIfNull(model);
        ArgumentNullException.ThrowIfNull(markerNames);
        var count = 0;
        foreach (var name in markerNames)
        {
            if (model.SegmentOfMarker(name) < 0)
            {
                count++;
            }
        }
        return count;
    }
}
