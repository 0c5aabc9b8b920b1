using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Model;

namespace MarkerRepair.Core.Tests.Skeleton;

/// <summary>
/// The rigid stage's mis-track rejection (a measurement too far from its segment's template) judges only from a fit
/// that kept three of the segment's other markers, all of them in a smaller segment: with a segment mate hidden, the
/// template placed by the rest and a prediction is good enough to fill a gap, not to overrule a measurement the filter
/// accepted.
/// </summary>
public sealed class MisTrackFitTests
{
    private const double Rate = 50;
    private const int Step = 300;

    private static readonly RepairOptions Options = RepairOptions.Default with { FeedStageEstimatesToFilter = false };

    /// <summary>The model's segment with the most markers (four on this figure).</summary>
    private static BodySegment Largest() => CalibratedFigure.Model.Segments.MaxBy(s => s.Markers.Count)!;

    /// <summary>Repairs the figure at 50 Hz with the first marker of its largest segment displaced by 28 mm from frame
    /// <see cref="Step"/> for 10 frames (inside the filter's 30 mm floor at 50 Hz, past the template's 5 spreads +
    /// 8 mm), and <paramref name="hidden"/> of its segment mates hidden over frames 280 to 330; the stage's rejections of
    /// the marker.</summary>
    private static int Rejections(int hidden)
    {
        var take = CalibratedFigure.Figure.MakeTake(seconds: 8, rateHz: Rate, noiseSdMetres: 0.0005, gapFraction: 0, seed: 31);
        var segment = Largest();
        var marker = take.IndexOf(segment.Markers[0].Name);
        var corrupted = take.Clone();
        for (var f = Step; f < Step + 10; f++)
        {
            corrupted.Set(f, marker, take.Get(f, marker) + new Geometry.Vec3(0.028, 0, 0));
        }
        for (var k = 1; k <= hidden; k++)
        {
            var mate = take.IndexOf(segment.Markers[k].Name);
            for (var f = 280; f < 330; f++)
            {
                corrupted.Set(f, mate, Geometry.Vec3.Missing);
            }
        }
        var result = TakeRepairer.Repair(corrupted, Options, null, BodyModelStages.ForTake(CalibratedFigure.Model));
        return result.Events.Count(e => e.Kind == RepairEventKind.StageRejected && e.Marker == marker);
    }

    [Fact]
    public void MisTrack_IsRejected_FromAFitOfTheSegmentsOtherMarkers_NotFromTooFewOfThem()
    {
        var size = Largest().Markers.Count;
        Assert.Equal(4, size);
        Assert.True(Rejections(hidden: 0) > 0, "the premise: the displacement is a mis-track the template rejects");
        // One mate hidden: two other markers and the prediction are left for the fit, and it does not judge (the solver
        // itself cannot tell the odd one out among three here; on the tennis serve, with predictions weighted in, it
        // did, and the stage's own rule keeps those fits from judging).
        Assert.Equal(0, Rejections(hidden: 1));
    }
}
