using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Skeleton;

/// <summary>
/// The skeleton stage (<see cref="FrameStagePoint.Skeleton"/>), after a <see cref="RigidBodyStage"/> on the
/// same model: places each segment whose markers are all hidden (or untrusted) from its neighbours' joint
/// centres with FABRIK, bone lengths kept, the twist about the bone from the filter's prediction early in the
/// gap and from the last known relative rotation later, and offers its markers' template positions
/// (provenance <see cref="SampleProvenance.Skeleton"/>) with a standard deviation that grows with the time
/// hidden, from an honest floor: while a segment is tracked, it is also placed as if hidden (from
/// its neighbours' joint centres, the twist a prior-horizon stale; one segment per frame, the segments taking
/// turns deterministically) and the RMS of that placement's error per marker is kept (<see cref="PlacementSdMetres"/>); the offer is never below it plus the growth. After each frame every segment's pose (tracked or placed) and every joint centre are readable
/// here (metres, the source's axes). Allocation-free per frame; not thread-safe.
/// </summary>
public sealed class SkeletonStage : IFrameStage
{
    private readonly RigidBodyStage _rigid;
    private readonly SkeletonSolver _solver;
    private readonly Vec3[] _jointCentres;
    private readonly double _baseSd;
    private readonly double _growth;
    private readonly int _memory;
    private readonly Vec3[] _placement;
    private readonly double[] _placementMs;
    private readonly int[] _placementCount;
    private int _placementCursor;

    /// <summary>Creates the stage; <paramref name="rigid"/> must run in the same session (it runs first).</summary>
    public SkeletonStage(RigidBodyStage rigid)
    {
        ArgumentNullException.ThrowIfNull(rigid);
        _rigid = rigid;
        _solver = new SkeletonSolver(rigid.Solver);
        _jointCentres = new Vec3[rigid.Model.Joints.Count];
        _baseSd = rigid.Options.SkeletonBaseSdMetres;
        _growth = rigid.Options.SkeletonSdGrowthMetresPerSecond;
        _memory = Math.Max(1, rigid.Options.ObservedErrorMemorySamples);
        _placement = new Vec3[rigid.Solver.LayoutMarkerCount];
        _placementMs = new double[rigid.Solver.LayoutMarkerCount];
        _placementCount = new int[rigid.Solver.LayoutMarkerCount];
        Array.Fill(_jointCentres, Vec3.Missing);
    }

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.Skeleton;

    /// <summary>Per segment (model order) its pose in the last frame: fitted, placed by the skeleton, or NaN.</summary>
    public ReadOnlySpan<RigidTransform> Poses => _solver.Poses;

    /// <summary>Per segment: placed by the skeleton in the last frame (all its markers hidden).</summary>
    public ReadOnlySpan<bool> Placed => _solver.Placed;

    /// <summary>Per model joint its centre in the last frame (from tracked or placed segments), metres; NaN when unknown.</summary>
    public ReadOnlySpan<Vec3> JointCentres => _jointCentres;

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(frame);
        ArgumentNullException.ThrowIfNull(context);
        var rigid = _rigid.Solver;
        _solver.Solve(context.PredictedPositions);

        var poses = _solver.Poses;
        var placed = _solver.Placed;
        var measured = rigid.JointCentres;
        for (var j = 0; j < _jointCentres.Length; j++)
        {
            if (measured[j].IsValid)
            {
                _jointCentres[j] = measured[j];
                continue;
            }
            var p = rigid.JointParent[j];
            var c = rigid.JointChild[j];
            _jointCentres[j] = poses[p].IsValid ? poses[p].Apply(rigid.CentreInParent[j])
                : poses[c].IsValid ? poses[c].Apply(rigid.CentreInChild[j]) : Vec3.Missing;
        }

        var segmentOf = rigid.SegmentOfMarker;
        var predicted = _solver.Predicted;
        var hidden = _solver.HiddenFrames;
        var status = context.Status;
        var rate = context.FrameRateHz;
        for (var i = 0; i < segmentOf.Length; i++)
        {
            var s = segmentOf[i];
            if (s < 0 || !placed[s] || !predicted[i].IsValid || RigidBodyStage.IsAccepted(status[i]))
            {
                continue;
            }
            if (!_solver.HasTrackedNeighbour(s))
            {
                // Hung only from segments placed themselves: the trials below, made with every neighbour tracked, say
                // nothing of it. No offer (on the synthetic take at seed 6 the early online model held the head with the
                // right upper arm; that segment's fit failed while the hand below it was hidden, and the hand, placed
                // through it, was 700 mm off while stating 50 mm; the evaluation's 1 s segment gaps at that seed went
                // from 51.5 to 35.9 mm RMSE).
                continue;
            }
            var spread = rigid.SpreadOfMarker(i);
            var drift = _baseSd + _growth * hidden[s] / rate;
            var sd = Math.Sqrt(spread * spread / 3 + drift * drift);
            // The template alone has shown this error where the marker was measured: a placement is no better.
            var observed = _rigid.ObservedSdMetres(i);
            if (observed > sd)
            {
                sd = observed + drift;
            }
            // Nor better than the skeleton's own placement of this segment has shown while it was tracked.
            var placedSd = PlacementSdMetres(i);
            if (double.IsNaN(placedSd))
            {
                // Its own placement never seen yet (a model just learned, or its neighbours never all tracked at
                // once): no offer. The body's figure says nothing of it: on the wheelchair sprint a marker off the
                // body, hung from it by the online model, was placed more than a metre away with the body's 15 mm.
                continue;
            }
            if (placedSd + drift > sd)
            {
                sd = placedSd + drift;
            }
            context.OfferEstimate(i, predicted[i], sd, SampleProvenance.Skeleton);
        }
        ObservePlacements(context);
    }

    /// <summary>
    /// Per axis, metres: the RMS error the skeleton's placement of this marker has shown, its segment placed from
    /// its tracked neighbours' joint centres as if hidden and compared with the accepted measurement (an
    /// exponentially weighted mean over the last <see cref="RigidBodyStageOptions.ObservedErrorMemorySamples"/>
    /// samples). NaN before the first sample.
    /// </summary>
    internal double PlacementSdMetres(int marker) =>
        _placementCount[marker] == 0 ? double.NaN : Math.Sqrt(_placementMs[marker] / 3);

    private void ObservePlacements(RepairContext context)
    {
        var rigid = _rigid.Solver;
        var status = context.Status;
        var raw = context.Measurements;
        var segments = rigid.SegmentCount;
        // A diagnostic: one segment placed per frame, the next one that can be (round robin from the cursor).
        for (var step = 0; step < segments; step++)
        {
            var s = (_placementCursor + step) % segments;
            if (!_solver.TryPlaceTracked(s, out var pose))
            {
                continue;
            }
            _placementCursor = (s + 1) % segments;
            _solver.PlaceMarkers(s, pose, _placement);
            var start = rigid.MarkerStart(s);
            for (var k = start; k < start + rigid.MarkerCount(s); k++)
            {
                var i = rigid.SlotOfModelMarker(k);
                if (i < 0 || !RigidBodyStage.IsAccepted(status[i]) || !raw[i].IsValid || !_placement[i].IsValid)
                {
                    continue;
                }
                var e2 = (_placement[i] - raw[i]).LengthSquared;
                var count = _placementCount[i] < _memory ? ++_placementCount[i] : _memory;
                _placementMs[i] += (e2 - _placementMs[i]) / count;
            }
            break;
        }
    }

    /// <inheritdoc />
    public void Reset()
    {
        _solver.Reset();
        Array.Fill(_jointCentres, Vec3.Missing);
        Array.Clear(_placementMs);
        Array.Clear(_placementCount);
        _placementCursor = 0;
    }
}
