using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// The rigid-body stage (<see cref="FrameStagePoint.RigidBody"/>): fits every segment of a
/// <see cref="BodyModel"/> by Horn to the markers the detect stage accepted (a segment short of markers
/// is completed by its parent's joint, the filter's predictions and its rotation prior), rejects
/// measurements further from their template than the calibrated spread allows (mis-tracks), and offers
/// each missing or rejected marker of a tracked segment its template position with a standard deviation
/// from its spread and the fit's residual (provenance <see cref="SampleProvenance.RigidBody"/>). After
/// each frame the segment poses, tracked flags, mean marker errors and joint centres are readable here
/// (metres, the source's axes). Allocation-free per frame; not thread-safe (one session's thread).
/// </summary>
public sealed class RigidBodyStage : IFrameStage
{
    private readonly RigidBodyStageOptions _options;
    private readonly RigidBodySolver _solver;
    private readonly string[] _segmentNames;
    private readonly Vec3[] _measured;
    private readonly double[] _weights;
    private readonly Vec3[] _predicted;
    private readonly double[] _predictedWeights;
    private readonly bool[] _tracked;
    private readonly int[] _segmentSize;
    private readonly double[] _lastDeviation;
    private readonly bool[] _lastRejected;
    private readonly Vec3[] _localOffset;
    private readonly double[] _offsetFitRms;
    private readonly int[] _stageRejectRun;
    private readonly double[] _observedMs;
    private readonly int[] _observedCount;
    private readonly double[] _recentMs;
    private readonly double[] _droppedSquares;
    private readonly int[] _droppedCount;

    /// <summary>Creates the stage for a model and a session's marker layout.</summary>
    /// <param name="model">The body model (markers matched to the layout by label; others are ignored).</param>
    /// <param name="markerNames">The session's marker labels, in slot order.</param>
    /// <param name="options">Tunables, or null for the defaults.</param>
    public RigidBodyStage(BodyModel model, IReadOnlyList<string> markerNames, RigidBodyStageOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(model);
        ArgumentNullException.ThrowIfNull(markerNames);
        _options = options ?? RigidBodyStageOptions.Default;
        _solver = new RigidBodySolver(model, markerNames, _options.ToSolverOptions());
        _segmentNames = new string[model.Segments.Count];
        for (var s = 0; s < _segmentNames.Length; s++)
        {
            _segmentNames[s] = model.Segments[s].Name;
        }
        var n = markerNames.Count;
        _measured = new Vec3[n];
        _weights = new double[n];
        _predicted = new Vec3[n];
        _predictedWeights = new double[n];
        _tracked = new bool[_segmentNames.Length];
        _segmentSize = new int[_segmentNames.Length];
        foreach (var s in _solver.SegmentOfMarker)
        {
            if (s >= 0)
            {
                _segmentSize[s]++;
            }
        }
        _lastDeviation = new double[n];
        _lastRejected = new bool[n];
        _localOffset = new Vec3[n];
        _offsetFitRms = new double[n];
        _stageRejectRun = new int[n];
        _observedMs = new double[n];
        _observedCount = new int[n];
        _recentMs = new double[n];
        _droppedSquares = new double[_segmentNames.Length];
        _droppedCount = new int[_segmentNames.Length];
        Array.Fill(_lastDeviation, double.NaN);
        Array.Fill(_localOffset, Vec3.Missing);
        Array.Fill(_offsetFitRms, double.PositiveInfinity);
    }

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.RigidBody;

    /// <summary>The options.</summary>
    public RigidBodyStageOptions Options => _options;

    /// <summary>The model.</summary>
    public BodyModel Model => _solver.Model;

    /// <summary>Segment names, in model order (the index of the spans below).</summary>
    public IReadOnlyList<string> SegmentNames => _segmentNames;

    /// <summary>Per segment its pose in the last frame (segment frame to the source's, metres); NaN when not tracked.</summary>
    public ReadOnlySpan<RigidTransform> Poses => _solver.Poses;

    /// <summary>Per segment: tracked from its own markers in the last frame.</summary>
    public ReadOnlySpan<bool> Tracked => _tracked;

    /// <summary>Per segment the RMS distance between its fitted template and the markers used, metres (Motive's
    /// mean marker error); NaN when not tracked.</summary>
    public ReadOnlySpan<double> MeanMarkerErrorMetres => _solver.RmsResidualMetres;

    /// <summary>Per model joint its centre in the last frame, metres; NaN when neither segment was tracked.</summary>
    public ReadOnlySpan<Vec3> JointCentres => _solver.JointCentres;

    internal RigidBodySolver Solver => _solver;

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(frame);
        ArgumentNullException.ThrowIfNull(context);
        var status = context.Status;
        var raw = context.Measurements;
        var predicted = context.PredictedPositions;
        var predictedSd = context.PredictedSdMetres;
        var measurementSd = context.MeasurementSdMetres;
        var maxPredictionWeight = _options.MaxPredictionWeight;
        for (var i = 0; i < _measured.Length; i++)
        {
            if (IsAccepted(status[i]) && raw[i].IsValid)
            {
                _measured[i] = raw[i];
                _weights[i] = 1;
                _predicted[i] = Vec3.Missing;
                _predictedWeights[i] = 0;
            }
            else
            {
                _measured[i] = Vec3.Missing;
                _weights[i] = 0;
                var sd = predictedSd[i];
                _predicted[i] = predicted[i];
                _predictedWeights[i] = predicted[i].IsValid && sd > 0 ? Math.Min(maxPredictionWeight, measurementSd * measurementSd / ((double)sd * sd)) : 0;
            }
        }
        _solver.PriorVelocityFadeFrames = _options.PriorVelocityFadeSeconds * context.FrameRateHz;
        _solver.Solve(_measured, _weights, _predicted, _predictedWeights);
        ObserveFillErrors();
        ObserveRecentDeviations(context.FrameRateHz);

        var quality = _solver.Quality;
        for (var s = 0; s < _tracked.Length; s++)
        {
            _tracked[s] = quality[s] != SegmentFitQuality.None;
        }
        var segmentOf = _solver.SegmentOfMarker;
        var markersUsed = _solver.MarkersUsed;
        var templatePredicted = _solver.Predicted;
        var misTracked = _solver.MisTracked;
        var deviation = _solver.DeviationMetres;
        Array.Clear(_droppedSquares);
        Array.Clear(_droppedCount);
        for (var i = 0; i < _measured.Length; i++)
        {
            // Measured markers the segment's fit left out as too far from their template: in this pose the template
            // does not fit them, nor perhaps the markers it fills.
            var s = segmentOf[i];
            if (s >= 0 && quality[s] != SegmentFitQuality.None && LeftOutByFit(i, misTracked, deviation))
            {
                _droppedSquares[s] += deviation[i] * deviation[i];
                _droppedCount[s]++;
            }
        }
        for (var i = 0; i < _measured.Length; i++)
        {
            var s = segmentOf[i];
            if (s < 0 || quality[s] == SegmentFitQuality.None)
            {
                continue;
            }
            // Only a template that fits the segment's other markers this frame (residual within the spread trusted
            // to judge) can call a marker mis-tracked: a loose fit means the model is wrong in this pose.
            if (misTracked[i] && _options.RejectMisTracks && _solver.SpreadOfMarker(i) <= _options.MaxRejectionSpreadMetres
                && _solver.RmsResidualMetres[s] <= _options.MaxRejectionSpreadMetres && IsSudden(i)
                && markersUsed[s] >= Math.Min(MinOthersForRejection, _segmentSize[s] - 1)
                && GeometryAllowsRejection(i, markersUsed[s], templatePredicted[i], context)
                && (markersUsed[s] >= _segmentSize[s] - 1 || TemplateBacksPrediction(i, templatePredicted[i], raw[i], context)))
            {
                // (Not when the distances to the marker's steadiest partners, of any segment, back the measurement
                // against the template: in the serve's fastest phase, with other markers of the segment hidden, the
                // fit of the few left misplaces the template, not the marker. Nor, from such a partial fit, when the
                // template is further from the filter's prediction than the measurement: the filter follows the marker.)
                if (_stageRejectRun[i] >= context.Options.AcceptStepAfterFrames && IsAccepted(context.Status[i]))
                {
                    // The detect stage has found every one of these measurements on the marker's own track for as
                    // long as it takes to accept a step: the template is what is wrong in this pose (a model
                    // learned from too little motion), not the marker. Accepted; judged afresh from here.
                    _stageRejectRun[i] = 0;
                    _lastRejected[i] = false;
                }
                else
                {
                    if (context.RejectMeasurement(i))
                    {
                        _stageRejectRun[i]++;
                    }
                    _lastRejected[i] = true;
                }
            }
            else
            {
                _stageRejectRun[i] = 0;
            }
            var pose = _solver.Poses[s];
            if (IsAccepted(context.Status[i]))
            {
                if (quality[s] == SegmentFitQuality.Full && templatePredicted[i].IsValid && raw[i].IsValid && pose.IsValid)
                {
                    // Where the measurement sits off its template, in the segment's frame (skin motion, a template
                    // averaged over other poses): carried with the segment when the marker is next held off.
                    _localOffset[i] = pose.Rotation.Conjugate().Rotate(raw[i] - templatePredicted[i]);
                    _offsetFitRms[i] = _solver.RmsResidualMetres[s];
                }
                continue;
            }
            if (!templatePredicted[i].IsValid)
            {
                continue;
            }
            var spread = _solver.SpreadOfMarker(i);
            var rms = _solver.RmsResidualMetres[s];

            var used = Math.Max(1, _solver.MarkersUsed[s]);
            // The spread already holds the marker's own noise: the template prediction is at least as good.
            var variance = (spread * spread + rms * rms / used) / 3;
            // Honest: never below the error this marker's fill has shown on frames where it was measured.
            // (NaN before its first leave-one-out sample: no floor yet; Math.Max would propagate the NaN.)
            var sd = Math.Max(Math.Sqrt(variance), MinSdMetres);
            var observedSd = ObservedSdMetres(i);
            if (observedSd > sd)
            {
                sd = observedSd;
            }
            var recentSd = _options.RecentDeviationInflation * Math.Sqrt(_recentMs[i] / 3);
            if (recentSd > sd)
            {
                sd = recentSd;
            }
            if (quality[s] == SegmentFitQuality.Partial)
            {
                sd += _options.PartialFitSdMetres;
                if (!_solver.TwistObserved[s])
                {
                    // The unobserved twist drifts from its prior: the longer since a full fit, the less certain. (Two
                    // markers and a joint centre off their line observe it: no drift then.)
                    sd += _options.SkeletonSdGrowthMetresPerSecond * Math.Min(_solver.FramesSinceFull[s], 100_000) / context.FrameRateHz;
                }
            }
            // The other measured markers of the segment its fit left out (this one too, when it is a mis-track this
            // stage has just rejected: its own deviation is not held against its fill): the fill is no surer than the
            // template was where it could be checked, per axis their mean square deviation from it. On the tennis
            // serve, early in the take, the online model held the whole racket arm as one group; with the hand hidden,
            // its fit kept two of four measured arm markers and placed the hand 540 mm off while stating 42 mm per axis.
            var self = LeftOutByFit(i, misTracked, deviation);
            var dropped = _droppedCount[s] - (self ? 1 : 0);
            if (dropped > 0)
            {
                var squares = _droppedSquares[s] - (self ? deviation[i] * deviation[i] : 0);
                sd = Math.Sqrt((sd * sd) + (Math.Max(0, squares) / dropped / 3));
            }
            var estimate = templatePredicted[i];
            var rejected = context.Status[i] == MeasurementStatus.Rejected;
            if (rejected && _localOffset[i].IsValid && pose.IsValid)
            {
                // A rejected measurement (a spike, a mis-track) of a marker seen a moment ago: its template
                // position moved by the segment, plus the offset it had from the template when last accepted.
                estimate += pose.Rotation.Rotate(_localOffset[i]);
            }
            // A rejected measurement of a fully fitted segment (three or more accepted markers this frame) that
            // is rigid, with the marker when last accepted and without it now (both fit residuals within the
            // spread trusted to judge mis-tracks): the fusion takes this estimate over the filter's extrapolation.
            if (context.OfferEstimate(i, estimate, sd, SampleProvenance.RigidBody) && rejected && quality[s] == SegmentFitQuality.Full
                && rms <= _options.MaxRejectionSpreadMetres && _offsetFitRms[i] <= _options.MaxRejectionSpreadMetres
                && !(ObservedSdMetres(i) > _options.MaxRejectionSpreadMetres))
            {
                context.MarkOfferFromFullFit(i);
            }
        }
        RememberDeviations(context.Status);
    }

    /// <inheritdoc />
    public void Reset()
    {
        _solver.Reset();
        Array.Clear(_tracked);
        Array.Fill(_lastDeviation, double.NaN);
        Array.Clear(_lastRejected);
        Array.Fill(_localOffset, Vec3.Missing);
        Array.Fill(_offsetFitRms, double.PositiveInfinity);
        Array.Clear(_stageRejectRun);
        Array.Clear(_observedMs);
        Array.Clear(_observedCount);
        Array.Clear(_recentMs);
    }

    /// <summary>
    /// Per axis, metres: the RMS error this marker's fill from its segment has shown (its template placed by a fit
    /// of the segment without it, against its accepted measurement; an exponentially weighted mean over the last
    /// <see cref="RigidBodyStageOptions.ObservedErrorMemorySamples"/> samples). NaN before the first sample.
    /// </summary>
    internal double ObservedSdMetres(int marker) =>
        _observedCount[marker] == 0 ? double.NaN : Math.Sqrt(_observedMs[marker] / 3);

    /// <summary>Updates each marker's recent mean square deviation from its template, on frames where it is
    /// measured, accepted and its segment fully fitted (see <see cref="RigidBodyStageOptions.RecentDeviationSeconds"/>).</summary>
    private void ObserveRecentDeviations(double frameRateHz)
    {
        var deviation = _solver.DeviationMetres;
        var segmentOf = _solver.SegmentOfMarker;
        var quality = _solver.Quality;
        var alpha = Math.Clamp(1.0 / (_options.RecentDeviationSeconds * frameRateHz), 0, 1);
        for (var i = 0; i < _recentMs.Length; i++)
        {
            var s = segmentOf[i];
            var d = deviation[i];
            if (s < 0 || quality[s] != SegmentFitQuality.Full || _weights[i] <= 0 || double.IsNaN(d))
            {
                continue;
            }
            _recentMs[i] += (d * d - _recentMs[i]) * alpha;
        }
    }

    private void ObserveFillErrors()
    {
        var loo = _solver.LeaveOneOutDeviationMetres;
        var memory = Math.Max(1, _options.ObservedErrorMemorySamples);
        for (var i = 0; i < loo.Length; i++)
        {
            var d = loo[i];
            if (double.IsNaN(d))
            {
                continue;
            }
            var count = _observedCount[i] < memory ? ++_observedCount[i] : memory;
            _observedMs[i] += (d * d - _observedMs[i]) / count;
        }
    }

    /// <summary>
    /// A mis-track is sudden: a ghost or a wrong reconstruction jumps away from the template, while skin
    /// motion and a template stretched past its calibrated poses drift there smoothly. Rejected when the
    /// deviation grew by half the allowance since the previous frame, or the marker was rejected then.
    /// </summary>
    private bool IsSudden(int i)
    {
        var previous = _lastDeviation[i];
        if (_lastRejected[i] || double.IsNaN(previous))
        {
            return true;
        }
        var allowance = _options.MisTrackSpreads * _solver.SpreadOfMarker(i) + _options.MisTrackFloorMetres;
        return _solver.DeviationMetres[i] - previous > 0.5 * allowance;
    }

    private void RememberDeviations(ReadOnlySpan<MeasurementStatus> status)
    {
        var deviation = _solver.DeviationMetres;
        for (var i = 0; i < _lastDeviation.Length; i++)
        {
            if (status[i] != MeasurementStatus.Rejected)
            {
                _lastRejected[i] = false;
            }
            // Keep the last deviation seen through frames where the marker or its segment is missing.
            if (!double.IsNaN(deviation[i]) && !_lastRejected[i])
            {
                _lastDeviation[i] = deviation[i];
            }
        }
    }

    /// <summary>Floor of an offered standard deviation, metres.</summary>
    internal const double MinSdMetres = 0.0002;

    /// <summary>A template judges a marker only when its fit kept this many of the segment's other markers (all of
    /// them in a smaller segment; a marker flagged as mis-tracked is not among those kept): two markers and a prediction
    /// place a template well enough to fill a gap, not to overrule a measurement. With this many or fewer, and the
    /// geometry stage present, the distances to the marker's steadiest partners must also back the template's position
    /// against the measurement; with more, the template judges alone.</summary>
    internal const int MinOthersForRejection = 3;

    /// <summary>The geometry's say in a mis-track rejection: never when the distances to the marker's steadiest partners
    /// back its measurement against the template's position; from a fit that kept <see cref="MinOthersForRejection"/>
    /// or fewer other markers, only when they back the template's position (without the geometry stage, always).</summary>
    private static bool GeometryAllowsRejection(int i, int kept, Vec3 templatePosition, RepairContext context)
    {
        var verdict = context.GeometryVerdict(i, templatePosition);
        return verdict <= 0 && (kept > MinOthersForRejection || context.Geometry is null || verdict < 0);
    }

    /// <summary>The template's position of marker <paramref name="i"/> lies nearer the filter's prediction than the
    /// measurement does (or there is no prediction to ask). A fit to part of a segment (some of its other markers hidden
    /// or left out) may judge a measurement only then: on the tennis serve, with 12 markers hidden from frame 134 (among
    /// them the racket arm's elbow, forearm and shoulder), the early online model's fit to the markers left placed RUPA's
    /// template ever further from the upper-arm marker the filter was following at 0.9 m/s, and RUPA was replaced for 9
    /// frames, up to 89 mm off.</summary>
    private static bool TemplateBacksPrediction(int i, Vec3 template, Vec3 measured, RepairContext context)
    {
        var p = context.PredictedPosition[i];
        return !p.IsValid || !template.IsValid || (template - p).LengthSquared < (measured - p).LengthSquared;
    }

    /// <summary>Marker <paramref name="i"/> was measured (it had a weight in the fit) and its segment's fit left it out as
    /// too far from its template, by a known deviation.</summary>
    private bool LeftOutByFit(int i, ReadOnlySpan<bool> misTracked, ReadOnlySpan<double> deviation) =>
        misTracked[i] && _weights[i] > 0 && double.IsFinite(deviation[i]);

    internal static bool IsAccepted(MeasurementStatus s) =>
        s is MeasurementStatus.Accepted or MeasurementStatus.Relabelled or MeasurementStatus.Swapped;
}
