using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// A consistency test of the stages' estimates of a marker, live (<see cref="FrameStagePoint.Skeleton"/>, after every
/// offer, before the <see cref="Rigid.DistanceGuardStage"/>), in the spirit of the offline fusion's
/// (<see cref="OfflineEstimates.MakeConsistent"/>).
/// <list type="bullet">
/// <item>Three or more offers (rigid-body, donor and skeleton fills): while one disagrees with the fusion of the others by
/// more than <see cref="OfflineEstimates.ConsistencyLimit"/> (squared difference per axis over their combined variance),
/// its variance is raised until it does not.</item>
/// <item>Two offers, the usual case (a hidden marker's segment is fitted, or placed by the skeleton, not both): two
/// estimates that differ by more than <see cref="PairTrigger"/> cannot both be as certain as they say, but which one is
/// wrong their difference does not tell. The filter's extrapolation decides when it sides clearly with one: within the
/// limit of it, and beyond the trigger of the other. The other's variance is raised until the two agree to the limit.</item>
/// </list>
/// The combined offer is then rebuilt from the raised variances, as <see cref="RepairContext.OfferEstimate"/> built it
/// (left alone when a marker had more offers than are kept). Within a gap the filter is fed the fused fills, so its
/// extrapolation is the fused track's own: a wrong first choice could reinforce itself. Judging pairs only where the
/// filter has not been fed since the marker's last measurement lost most of what the rule gains on the tennis
/// serve (geometric mean of realtime RMSE 1.024 to 1.028 of the rule's, seeds 1 to 3) and gained the synthetic take 0.6%.
/// Why: on the tennis serve the skeleton placed a hidden C7 600 mm off while stating 55 mm per axis, beside a donor fill
/// 44 mm off stating 32 mm, and the inverse-variance fusion of the two was 150 mm off; early in the take a rigid fill
/// from a trunk segment still being learned was 300 mm off while stating 13 mm. Allocation-free; not thread-safe.
/// </summary>
internal sealed class OfferConsistencyStage : IFrameStage
{
    /// <summary>Two offers are judged only when they differ by more than this (squared difference per axis over their
    /// summed variance, six standard deviations): with a lower trigger, two offers erring to opposite sides, whose
    /// average was better than either, were pulled apart (the synthetic take's 30-frame gaps of single markers went from
    /// 5.9 to 9.2 mm RMSE with the limit itself as the trigger).</summary>
    internal const double PairTrigger = 36.0;

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.Skeleton;

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(context);
        Span<Vec3> p = stackalloc Vec3[RepairContext.OfferSlots];
        Span<double> variance = stackalloc double[RepairContext.OfferSlots];
        Span<OfflineEstimates.EstimateKind> kind = stackalloc OfflineEstimates.EstimateKind[RepairContext.OfferSlots];
        kind.Clear();
        var counts = context.SlotCount;
        var predictedPositions = context.PredictedPositions;
        var predictedSds = context.PredictedSdMetres;
        for (var i = 0; i < counts.Length; i++)
        {
            var count = (int)counts[i];
            if (count < 2 || count > RepairContext.OfferSlots)
            {
                // (More offers than are kept: the combination could not be rebuilt; left as it is.)
                continue;
            }
            var at = i * RepairContext.OfferSlots;
            for (var q = 0; q < count; q++)
            {
                p[q] = context.SlotPosition[at + q];
                var sd = Math.Max(context.SlotSd[at + q], MinSdMetres);
                variance[q] = sd * sd;
            }
            if (count >= 3)
            {
                OfflineEstimates.MakeConsistent(p[..count], variance[..count], kind[..count]);
            }
            else if (!JudgePair(p, variance, predictedPositions[i], predictedSds[i]))
            {
                continue;
            }
            Rebuild(context, i, p[..count], variance[..count]);
        }
    }

    /// <summary>The two-offer rule; true when it raised a variance.</summary>
    internal static bool JudgePair(Span<Vec3> p, Span<double> variance, Vec3 predicted, double predictedSd)
    {
        if (!predicted.IsValid || !(predictedSd > 0))
        {
            return false;
        }
        var square = (p[0] - p[1]).LengthSquared / 3;
        if (square / (variance[0] + variance[1]) <= PairTrigger)
        {
            return false;
        }
        var limit = OfflineEstimates.ConsistencyLimit;
        var filterVariance = predictedSd * predictedSd;
        var r0 = (p[0] - predicted).LengthSquared / 3 / (variance[0] + filterVariance);
        var r1 = (p[1] - predicted).LengthSquared / 3 / (variance[1] + filterVariance);
        int blamed;
        if (r0 > PairTrigger && r1 <= limit)
        {
            blamed = 0;
        }
        else if (r1 > PairTrigger && r0 <= limit)
        {
            blamed = 1;
        }
        else
        {
            return false;
        }
        variance[blamed] = Math.Max(variance[blamed], (square / limit) - variance[1 - blamed]);
        return true;
    }

    /// <summary>The combined offer of marker <paramref name="i"/> rebuilt from its offers with their (raised) variances, in
    /// the order they were made; the winning source is the one that was most certain when it came.</summary>
    private static void Rebuild(RepairContext context, int i, ReadOnlySpan<Vec3> p, ReadOnlySpan<double> variance)
    {
        var at = i * RepairContext.OfferSlots;
        var changed = false;
        var fullFitRaised = false;
        var fullFitSlot = context.FullFitSlot[i];
        for (var q = 0; q < p.Length; q++)
        {
            var sd = Math.Max(context.SlotSd[at + q], MinSdMetres);
            var raised = variance[q] > sd * sd * (1 + 1e-9);
            changed |= raised;
            fullFitRaised |= raised && q == fullFitSlot;
        }
        if (!changed)
        {
            return;
        }
        var position = p[0];
        var combined = Math.Sqrt(variance[0]);
        var winner = 0;
        for (var q = 1; q < p.Length; q++)
        {
            var sd = Math.Sqrt(variance[q]);
            if (sd < combined)
            {
                winner = q;
            }
            position = RepairContext.Combine(position, combined, p[q], sd, out combined);
        }
        context.OfferPosition[i] = position;
        context.OfferSd[i] = (float)combined;
        context.OfferSource[i] = context.SlotSource[at + winner];
        if (fullFitRaised || winner != fullFitSlot)
        {
            // A full fit found inconsistent (or no longer the offer that carries the most weight) no longer overrules
            // the filter for a rejected measurement.
            context.OfferFromFullFit[i] = false;
        }
    }

    /// <summary>Floor of an offer's standard deviation here, metres (1 um).</summary>
    private const double MinSdMetres = 1e-6;

    /// <inheritdoc />
    public void Reset()
    {
    }
}
