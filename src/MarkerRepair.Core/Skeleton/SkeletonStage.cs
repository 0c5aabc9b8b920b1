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
/// hidden. After each frame every segment's pose (tracked or placed) and every joint centre are readable
/// here (metres, the source's axes). Allocation-free per frame; not thread-safe.
/// </summary>
public sealed class SkeletonStage : IFrameStage
{
    private readonly RigidBodyStage _rigid;
    private readonly SkeletonSolver _solver;
    private readonly Vec3[] _jointCentres;
    private readonly double _baseSd;
    private readonly double _growth;

    /// <summary>Creates the stage; <paramref name="rigid"/> must run in the same session (it runs first).</summary>
    public SkeletonStage(RigidBodyStage rigid)
    {
        ArgumentNullException.ThrowIfNull(rigid);
        _rigid = rigid;
        _solver = new SkeletonSolver(rigid.Solver);
        _jointCentres = new Vec3[rigid.Model.Joints.Count];
        _baseSd = rigid.Options.SkeletonBaseSdMetres;
        _growth = rigid.Options.SkeletonSdGrowthMetresPerSecond;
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
            var spread = rigid.SpreadOfMarker(i);
            var drift = _baseSd + _growth * hidden[s] / rate;
            var sd = Math.Sqrt(spread * spread / 3 + drift * drift);
            // The template alone has shown this error where the marker was measured: a placement is no better.
            var observed = _rigid.ObservedSdMetres(i);
            if (observed > sd)
            {
                sd = observed + drift;
            }
            context.OfferEstimate(i, predicted[i], sd, SampleProvenance.Skeleton);
        }
    }

    /// <inheritdoc />
    public void Reset()
    {
        _solver.Reset();
        Array.Fill(_jointCentres, Vec3.Missing);
    }
}
