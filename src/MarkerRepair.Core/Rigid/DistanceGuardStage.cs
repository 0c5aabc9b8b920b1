using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// The body's reach as a lower bound on the error of a fill (<see cref="FrameStagePoint.Skeleton"/>, after every
/// offer). A hidden marker cannot be further from the markers that have moved rigidly with it than their distance
/// has been seen to vary: for the <see cref="Constraints"/> best-ranked donors of a <see cref="DonorFillStage"/> that
/// are measured now, a candidate (the filter's extrapolation, the best stage offer) whose distance to a donor lies
/// outside the shortest and longest distance the pair has shown since the start, widened by
/// <see cref="ToleranceFloorMetres"/> and <see cref="ToleranceSds"/> of the pair's recent standard deviation, is at
/// least that excess away from the truth. (The widening keeps a marker that merely moves independently of this one,
/// whose range of distances is still being explored, from counting as a constraint.) The RMS of those excesses is added (in quadrature, per axis) to the candidate's standard deviation,
/// so that the fusion prefers the estimate the body allows: a constant-velocity extrapolation of a hand at 10 m/s
/// flies off its forearm in a tenth of a second, while the elbow it hangs from is still measured. Allocation-free;
/// not thread-safe.
/// </summary>
public sealed class DistanceGuardStage : IFrameStage
{
    /// <summary>Donors checked per marker.</summary>
    public const int Constraints = 6;

    /// <summary>Widening of a pair's range of distances seen (both ends), metres.</summary>
    public const double ToleranceFloorMetres = 0.01;

    /// <summary>Widening of a pair's range of distances seen (both ends), in the pair's recent standard deviations.</summary>
    public const double ToleranceSds = 3.0;

    private readonly DonorFillStage _donors;

    /// <summary>Creates the guard over the statistics of a donor stage of the same session.</summary>
    public DistanceGuardStage(DonorFillStage donors)
    {
        ArgumentNullException.ThrowIfNull(donors);
        _donors = donors;
    }

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.Skeleton;

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(frame);
        ArgumentNullException.ThrowIfNull(context);
        var trusted = _donors.Trusted;
        var raw = context.Measurements;
        for (var i = 0; i < trusted.Length; i++)
        {
            if (trusted[i])
            {
                continue;
            }
            var ranking = _donors.Ranking(i);
            if (ranking.IsEmpty)
            {
                continue;
            }
            var predicted = context.PredictedPosition[i];
            if (predicted.IsValid && !float.IsNaN(context.PredictedSd[i]))
            {
                var excess2 = Excess2(i, predicted, ranking, trusted, raw);
                if (excess2 > 0)
                {
                    var sd = (double)context.PredictedSd[i];
                    context.PredictedSd[i] = (float)Math.Sqrt((sd * sd) + (excess2 / 3));
                }
            }
            var offerSd = context.OfferSd[i];
            if (!float.IsNaN(offerSd))
            {
                var excess2 = Excess2(i, context.OfferPosition[i], ranking, trusted, raw);
                if (excess2 > 0)
                {
                    context.OfferSd[i] = (float)Math.Sqrt(((double)offerSd * offerSd) + (excess2 / 3));
                }
            }
        }
    }

    /// <inheritdoc />
    public void Reset()
    {
    }

    /// <summary>Mean square excess (metres squared) of a candidate's distances to the measured donors beyond their tolerance.</summary>
    private double Excess2(int i, Vec3 candidate, ReadOnlySpan<int> ranking, ReadOnlySpan<bool> trusted, ReadOnlySpan<Vec3> raw)
    {
        var pairs = _donors.Pairs;
        var used = 0;
        var sum = 0.0;
        for (var q = 0; q < ranking.Length && used < Constraints; q++)
        {
            var j = ranking[q];
            if (!trusted[j])
            {
                continue;
            }
            var sd = pairs.Sd(i, j);
            if (double.IsNaN(sd) || !pairs.TryRange(i, j, out var min, out var max))
            {
                continue;
            }
            used++;
            var d = (candidate - raw[j]).Length;
            var off = Math.Max(d - max, min - d) - ToleranceFloorMetres - (ToleranceSds * sd);
            if (off > 0)
            {
                sum += off * off;
            }
        }
        return used == 0 ? 0 : sum / used;
    }
}
