using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Per-frame rigid-body tracking for the segments of a <see cref="BodyModel"/>: each segment is fitted
/// by <see cref="HornSolver"/> to its trusted markers (weighted by confidence; a segment with fewer than
/// three is completed by its parent's joint centre, the filter's predictions and its rotation prior),
/// markers further from their template prediction than k x spread (+ a floor) are flagged as
/// mis-tracks and left out of the fit (leave-one-out), every marker's template prediction is computed,
/// and the joint centres. Markers whose model position is unknown are learned from tracked frames.
/// Segments are solved parents first. Positions in metres in the layout's marker order. All storage is
/// preallocated: <see cref="Solve"/> allocates nothing. Not thread-safe.
/// </summary>
internal sealed class RigidBodySolver
{
    private readonly RigidBodySolverOptions _options;
    private readonly int _layoutCount;

    // Per segment.
    private readonly int[] _start;
    private readonly int[] _count;
    private readonly int[] _parentSegment;
    private readonly int[] _parentJoint;
    private readonly int[] _order;
    private readonly RigidTransform[] _pose;
    private readonly SegmentFitQuality[] _quality;
    private readonly bool[] _twistObserved;
    private readonly double[] _rms;
    private readonly int[] _used;
    private readonly Quat[] _lastRotation;
    private readonly int[] _lastAge;
    private readonly Quat[] _relative;
    private readonly int[] _lastSinceFull;
    private readonly Quat[] _fullStep;
    private readonly int[] _relativeAge;
    private readonly int[] _relativeSinceFull;
    private readonly Quat[] _relativeStep;
    private readonly double[] _radius;
    private readonly int[] _framesSinceFull;

    // Per model marker (flat, segment by segment).
    private readonly int[] _slot;
    private readonly Vec3[] _template;
    private readonly double[] _spread;
    private readonly Vec3[] _learnMean;
    private readonly double[] _learnM2;
    private readonly int[] _learnCount;

    // Per joint.
    private readonly int[] _jointParent;
    private readonly int[] _jointChild;
    private readonly Vec3[] _centreInParent;
    private readonly Vec3[] _centreInChild;
    private readonly Vec3[] _jointCentre;

    // Per layout marker.
    private readonly int[] _segmentOfSlot;
    private readonly int[] _modelIndexOfSlot;
    private readonly Vec3[] _predicted;
    private readonly double[] _deviation;
    private readonly double[] _looDeviation;
    private readonly bool[] _misTracked;
    private readonly int[] _looCursor;

    // Leave-one-out round robin over the segments (a position in the solve order): one fitted segment per frame.
    private int _looOrderCursor;

    // Scratch for one segment's fit.
    private readonly Vec3[] _fitTemplate;
    private readonly Vec3[] _fitMeasured;
    private readonly double[] _fitWeight;
    private readonly int[] _fitModelIndex;

    /// <summary>Creates a solver for <paramref name="model"/> on a frame layout with the given marker labels
    /// (model markers absent from the layout are ignored; layout markers absent from the model are left alone).</summary>
    public RigidBodySolver(BodyModel model, IReadOnlyList<string> layoutMarkerNames, RigidBodySolverOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(model);
        ArgumentNullException.ThrowIfNull(layoutMarkerNames);
        _options = options ?? RigidBodySolverOptions.Default;
        Model = model;
        _layoutCount = layoutMarkerNames.Count;
        var slotOf = new Dictionary<string, int>(StringComparer.Ordinal);
        for (var i = 0; i < layoutMarkerNames.Count; i++)
        {
            slotOf.TryAdd(layoutMarkerNames[i], i);
        }
        var segments = model.Segments.Count;
        SegmentCount = segments;
        _start = new int[segments];
        _count = new int[segments];
        _parentSegment = (int[])model.ParentSegment.Clone();
        _parentJoint = (int[])model.ParentJoint.Clone();
        _order = (int[])model.Order.Clone();
        _pose = new RigidTransform[segments];
        _quality = new SegmentFitQuality[segments];
        _twistObserved = new bool[segments];
        _rms = new double[segments];
        _used = new int[segments];
        _lastRotation = new Quat[segments];
        _lastAge = new int[segments];
        _relative = new Quat[segments];
        _lastSinceFull = new int[segments];
        _fullStep = new Quat[segments];
        _relativeAge = new int[segments];
        _relativeSinceFull = new int[segments];
        _relativeStep = new Quat[segments];
        _radius = new double[segments];
        _framesSinceFull = new int[segments];
        var total = 0;
        var largest = 0;
        foreach (var s in model.Segments)
        {
            total += s.Markers.Count;
            largest = Math.Max(largest, s.Markers.Count);
        }
        _slot = new int[total];
        _template = new Vec3[total];
        _spread = new double[total];
        _learnMean = new Vec3[total];
        _learnM2 = new double[total];
        _learnCount = new int[total];
        _segmentOfSlot = new int[_layoutCount];
        _modelIndexOfSlot = new int[_layoutCount];
        Array.Fill(_segmentOfSlot, -1);
        Array.Fill(_modelIndexOfSlot, -1);
        var k = 0;
        for (var s = 0; s < segments; s++)
        {
            _start[s] = k;
            _count[s] = model.Segments[s].Markers.Count;
            foreach (var m in model.Segments[s].Markers)
            {
                _slot[k] = slotOf.TryGetValue(m.Name, out var slot) ? slot : -1;
                _template[k] = m.LocalPositionMetres;
                _spread[k] = double.IsNaN(m.SpreadMetres) ? _options.DefaultSpreadMetres : m.SpreadMetres;
                if (_slot[k] >= 0)
                {
                    _segmentOfSlot[_slot[k]] = s;
                    _modelIndexOfSlot[_slot[k]] = k;
                }
                k++;
            }
            double r2 = 0;
            var nr = 0;
            foreach (var m in model.Segments[s].Markers)
            {
                if (m.LocalPositionMetres.IsValid)
                {
                    r2 += m.LocalPositionMetres.LengthSquared;
                    nr++;
                }
            }
            _radius[s] = nr > 0 ? Math.Sqrt(r2 / nr) : 0.05;
        }
        var joints = model.Joints.Count;
        _jointParent = new int[joints];
        _jointChild = new int[joints];
        _centreInParent = new Vec3[joints];
        _centreInChild = new Vec3[joints];
        _jointCentre = new Vec3[joints];
        for (var j = 0; j < joints; j++)
        {
            _jointParent[j] = model.IndexOfSegment(model.Joints[j].Parent);
            _jointChild[j] = model.IndexOfSegment(model.Joints[j].Child);
            _centreInParent[j] = model.Joints[j].CentreInParentMetres;
            _centreInChild[j] = model.Joints[j].CentreInChildMetres;
        }
        // Room for a segment's markers, its joints and one prediction per marker.
        var scratch = 2 * largest + joints + 1;
        _fitTemplate = new Vec3[scratch];
        _fitMeasured = new Vec3[scratch];
        _fitWeight = new double[scratch];
        _fitModelIndex = new int[scratch];
        _predicted = new Vec3[_layoutCount];
        _deviation = new double[_layoutCount];
        _looDeviation = new double[_layoutCount];
        _misTracked = new bool[_layoutCount];
        _looCursor = new int[segments];
        Reset();
    }

    public BodyModel Model { get; }

    /// <summary>Time constant, in frames, with which a segment's last angular velocity fades when its rotation prior is
    /// carried past its last full fit (the rigid analogue of the filter's coasting velocity); 0 holds the last rotation.
    /// Set by the stage from <see cref="RigidBodyStageOptions.PriorVelocityFadeSeconds"/> and the frame rate.</summary>
    public double PriorVelocityFadeFrames { get; set; }

    public int SegmentCount { get; }

    public int LayoutMarkerCount => _layoutCount;

    /// <summary>Per segment its pose this frame (segment frame to the take's), Missing when not tracked.</summary>
    public ReadOnlySpan<RigidTransform> Poses => _pose;

    /// <summary>Per segment how it was posed this frame.</summary>
    public ReadOnlySpan<SegmentFitQuality> Quality => _quality;

    /// <summary>Per segment the RMS residual of its fit over the markers kept, metres (NaN when not tracked).</summary>
    public ReadOnlySpan<double> RmsResidualMetres => _rms;

    /// <summary>Per segment: its fit this frame determined the whole rotation from its points (three or more markers, or
    /// fewer completed by a joint centre or predictions, not collinear); false when the twist came from the prior.</summary>
    internal ReadOnlySpan<bool> TwistObserved => _twistObserved;

    /// <summary>Per segment how many measured markers its fit used.</summary>
    public ReadOnlySpan<int> MarkersUsed => _used;

    /// <summary>Per layout marker its template prediction from its tracked segment, metres; Missing otherwise.</summary>
    public ReadOnlySpan<Vec3> Predicted => _predicted;

    /// <summary>Per layout marker: distance from the measurement to its template prediction, metres (NaN if either is missing).</summary>
    public ReadOnlySpan<double> DeviationMetres => _deviation;

    /// <summary>Per layout marker: flagged this frame as a mis-track (measured, but too far from its segment's template).</summary>
    public ReadOnlySpan<bool> MisTracked => _misTracked;

    /// <summary>Per layout marker: the distance (metres) between its accepted measurement and its template placed by
    /// a fit of its segment WITHOUT it (leave one out: what the fill would have been had it been hidden), for ONE
    /// marker per frame: the segments take turns (the next fitted segment with two or more kept markers in solve
    /// order, deterministic), and within a segment its kept markers take turns; NaN for all the others.</summary>
    public ReadOnlySpan<double> LeaveOneOutDeviationMetres => _looDeviation;

    /// <summary>Per model joint its centre this frame, metres (mean of the two segments' placements where both are tracked); Missing when neither is.</summary>
    public ReadOnlySpan<Vec3> JointCentres => _jointCentre;

    /// <summary>Per segment: frames since it was last fitted from three or more markers (0 when it is now).</summary>
    public ReadOnlySpan<int> FramesSinceFull => _framesSinceFull;

    /// <summary>Per layout marker its segment index, or -1.</summary>
    public ReadOnlySpan<int> SegmentOfMarker => _segmentOfSlot;

    internal ReadOnlySpan<int> ParentSegment => _parentSegment;

    internal ReadOnlySpan<int> ParentJoint => _parentJoint;

    internal ReadOnlySpan<int> Order => _order;

    internal ReadOnlySpan<int> JointParent => _jointParent;

    internal ReadOnlySpan<int> JointChild => _jointChild;

    internal ReadOnlySpan<Vec3> CentreInParent => _centreInParent;

    internal ReadOnlySpan<Vec3> CentreInChild => _centreInChild;

    /// <summary>Model markers of a segment: start index into the flat model-marker arrays.</summary>
    internal int MarkerStart(int segment) => _start[segment];

    internal int MarkerCount(int segment) => _count[segment];

    internal int SlotOfModelMarker(int modelMarker) => _slot[modelMarker];

    internal Vec3 TemplateOf(int modelMarker) => _template[modelMarker];

    internal double SpreadOf(int modelMarker) => _spread[modelMarker];

    /// <summary>Per layout marker its spread (metres), NaN for markers not in the model.</summary>
    public double SpreadOfMarker(int slot) => _modelIndexOfSlot[slot] < 0 ? double.NaN : _spread[_modelIndexOfSlot[slot]];

    /// <summary>Per layout marker its template (segment-frame) position, Missing for markers not in the model or not yet learned.</summary>
    public Vec3 TemplateOfMarker(int slot) => _modelIndexOfSlot[slot] < 0 ? Vec3.Missing : _template[_modelIndexOfSlot[slot]];

    /// <summary>The rotation prior a segment would use this frame (after its parent is solved).</summary>
    internal Quat LastRotation(int segment) => _lastAge[segment] <= _options.PriorMaxAgeFrames ? _lastRotation[segment] : Quat.Missing;

    /// <summary>The last known rotation of a segment relative to its parent, Missing when never seen together.</summary>
    internal Quat RelativeToParent(int segment) => _relative[segment];

    /// <summary>Forgets the priors and learned markers' partial statistics.</summary>
    public void Reset()
    {
        Array.Fill(_pose, RigidTransform.Missing);
        Array.Fill(_quality, SegmentFitQuality.None);
        Array.Clear(_twistObserved);
        Array.Fill(_rms, double.NaN);
        Array.Clear(_used);
        Array.Fill(_lastRotation, Quat.Missing);
        Array.Fill(_lastAge, int.MaxValue / 2);
        Array.Fill(_framesSinceFull, int.MaxValue / 2);
        Array.Fill(_relative, Quat.Missing);
        Array.Clear(_lastSinceFull);
        Array.Fill(_fullStep, Quat.Missing);
        Array.Fill(_relativeAge, int.MaxValue / 2);
        Array.Clear(_relativeSinceFull);
        Array.Fill(_relativeStep, Quat.Missing);
        Array.Fill(_predicted, Vec3.Missing);
        Array.Fill(_deviation, double.NaN);
        Array.Fill(_looDeviation, double.NaN);
        Array.Clear(_looCursor);
        _looOrderCursor = 0;
        Array.Clear(_misTracked);
        Array.Fill(_jointCentre, Vec3.Missing);
        Array.Clear(_learnCount);
        Array.Clear(_learnM2);
        Array.Fill(_learnMean, Vec3.Zero);
    }

    /// <summary>
    /// Solves one frame.
    /// </summary>
    /// <param name="measured">Per layout marker its measurement, metres; Missing where none.</param>
    /// <param name="weights">Per layout marker its confidence (0 = not trusted); empty for 1 wherever measured.</param>
    /// <param name="predicted">Per layout marker a prediction (the filter's), used only to complete a segment with fewer
    /// than three trusted markers; empty for none.</param>
    /// <param name="predictedWeights">Weights of the predictions (small: 0.05 to 0.3); empty with <paramref name="predicted"/>.</param>
    public void Solve(ReadOnlySpan<Vec3> measured, ReadOnlySpan<double> weights, ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> predictedWeights)
    {
        if (measured.Length != _layoutCount || (!weights.IsEmpty && weights.Length != _layoutCount)
            || (!predicted.IsEmpty && (predicted.Length != _layoutCount || predictedWeights.Length != _layoutCount)))
        {
            throw new ArgumentException($"spans must have one entry per layout marker ({_layoutCount})", nameof(measured));
        }
        Array.Fill(_predicted, Vec3.Missing);
        Array.Fill(_deviation, double.NaN);
        Array.Fill(_looDeviation, double.NaN);
        Array.Clear(_misTracked);
        var looDone = false;
        for (var p = 0; p < _order.Length; p++)
        {
            // Only the first eligible segment at or after the round-robin cursor runs the (diagnostic) leave-one-out.
            var looRan = SolveSegment(_order[p], measured, weights, predicted, predictedWeights, !looDone && p >= _looOrderCursor);
            if (looRan)
            {
                looDone = true;
                _looOrderCursor = p + 1;
            }
        }
        if (!looDone || _looOrderCursor >= _order.Length)
        {
            _looOrderCursor = 0;
        }
        for (var s = 0; s < SegmentCount; s++)
        {
            var full = _quality[s] == SegmentFitQuality.Full;
            _framesSinceFull[s] = full ? 0 : Math.Min(_framesSinceFull[s] + 1, int.MaxValue / 2);
            if (_relativeAge[s] < int.MaxValue / 2)
            {
                _relativeAge[s]++;
            }
            if (_quality[s] != SegmentFitQuality.None)
            {
                var rotation = _pose[s].Rotation;
                if (full && _lastAge[s] == 0 && _lastSinceFull[s] == 0 && _lastRotation[s].IsValid)
                {
                    // Two full fits in a row: the segment's angular velocity, as one frame's rotation.
                    _fullStep[s] = (rotation * _lastRotation[s].Conjugate()).Normalized();
                }
                _lastSinceFull[s] = _framesSinceFull[s];
                _lastRotation[s] = rotation;
                _lastAge[s] = 0;
                var p = _parentSegment[s];
                if (p >= 0 && _quality[p] != SegmentFitQuality.None && (full || _quality[p] == SegmentFitQuality.Full))
                {
                    var relative = _pose[p].Rotation.Conjugate() * rotation;
                    var bothFull = full && _quality[p] == SegmentFitQuality.Full;
                    if (bothFull && _relativeAge[s] == 1 && _relativeSinceFull[s] == 0 && _relative[s].IsValid)
                    {
                        _relativeStep[s] = (relative * _relative[s].Conjugate()).Normalized();
                    }
                    _relativeSinceFull[s] = bothFull ? 0 : Math.Min(_relativeSinceFull[s] + _relativeAge[s], 100_000);
                    _relative[s] = relative;
                    _relativeAge[s] = 0;
                }
            }
            else if (_lastAge[s] < int.MaxValue / 2)
            {
                _lastAge[s]++;
            }
        }
        for (var j = 0; j < _jointCentre.Length; j++)
        {
            var p = _jointParent[j];
            var c = _jointChild[j];
            var hasP = _quality[p] != SegmentFitQuality.None;
            var hasC = _quality[c] != SegmentFitQuality.None;
            _jointCentre[j] = hasP && hasC
                ? 0.5 * (_pose[p].Apply(_centreInParent[j]) + _pose[c].Apply(_centreInChild[j]))
                : hasP ? _pose[p].Apply(_centreInParent[j]) : hasC ? _pose[c].Apply(_centreInChild[j]) : Vec3.Missing;
        }
    }

    /// <summary>Fits segment <paramref name="s"/>; runs its leave-one-out when <paramref name="leaveOneOut"/> and it is
    /// fitted with two or more kept markers. True when the leave-one-out ran.</summary>
    private bool SolveSegment(int s, ReadOnlySpan<Vec3> measured, ReadOnlySpan<double> weights, ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> predictedWeights, bool leaveOneOut)
    {
        _pose[s] = RigidTransform.Missing;
        _quality[s] = SegmentFitQuality.None;
        _twistObserved[s] = false;
        _rms[s] = double.NaN;
        _used[s] = 0;
        var start = _start[s];
        var end = start + _count[s];
        var prior = Prior(s);
        var n = Assemble(s, measured, weights, predicted, predictedWeights, -1, prior, out var measuredCount, out var jointEntry);
        if (measuredCount == 0)
        {
            return false;
        }

        var hornOptions = HornOptions.WithPrior(prior);

        var template = _fitTemplate.AsSpan(0, n);
        var points = _fitMeasured.AsSpan(0, n);
        var w8 = _fitWeight.AsSpan(0, n);
        if (!HornSolver.TrySolve(template, points, w8, hornOptions, out var fit))
        {
            return false;
        }

        // Mis-tracks: leave one out while a measured marker is outside its allowance. Candidates that
        // leave every other marker within its allowance win; among them the one with the smallest
        // residual plus the rotation jump from the prior (two-point fits always fit, the prior tells).
        // Outliers can only be told apart with redundancy: three or more measured markers.
        var removed = 0;
        while (measuredCount >= 3 && WorstViolation(fit.Pose, measuredCount) > 0)
        {
            if (measuredCount - removed - 1 < 3 && jointEntry >= 0)
            {
                _fitWeight[jointEntry] = _options.JointWeight;
            }
            var bestIndex = -1;
            var bestScore = double.PositiveInfinity;
            var bestConsistent = false;
            HornFit bestFit = default;
            for (var e = 0; e < measuredCount; e++)
            {
                if (_fitWeight[e] == 0)
                {
                    continue;
                }
                var saved = _fitWeight[e];
                _fitWeight[e] = 0;
                if (HornSolver.TrySolve(template, points, w8, hornOptions, out var trial))
                {
                    var violation = WorstViolation(trial.Pose, measuredCount);
                    var consistent = violation <= 0;
                    var score = consistent
                        ? trial.RmsResidualMetres + (prior.IsValid ? Angle(trial.Pose.Rotation, prior) * _radius[s] : 0)
                        : violation;
                    if ((consistent && !bestConsistent) || (consistent == bestConsistent && score < bestScore))
                    {
                        bestScore = score;
                        bestIndex = e;
                        bestConsistent = consistent;
                        bestFit = trial;
                    }
                }
                _fitWeight[e] = saved;
            }
            if (bestIndex < 0)
            {
                ClearFlags(measuredCount);
                return false; // cannot tell which marker is wrong
            }
            _fitWeight[bestIndex] = 0;
            _misTracked[_slot[_fitModelIndex[bestIndex]]] = true;
            removed++;
            fit = bestFit;
            if (measuredCount - removed <= 0)
            {
                ClearFlags(measuredCount);
                return false;
            }
        }
        var kept = measuredCount - removed;
        // Consensus: a template that only a minority of the segment's measured markers still fit is wrong for this
        // pose (a segment learned from too little motion, bending now), not most of its markers mis-tracked; a fit
        // of the few that happen to agree would place the rest anywhere, with the small residual of those few.
        if (fit.RmsResidualMetres > _options.MaxFitRmsMetres || 2 * kept < measuredCount)
        {
            ClearFlags(measuredCount);
            return false;
        }

        _pose[s] = fit.Pose;
        var looRan = false;
        if (leaveOneOut && kept >= 2)
        {
            LeaveOneOut(s, measuredCount, measured, weights, predicted, predictedWeights, prior);
            looRan = true;
        }
        _used[s] = kept;
        _quality[s] = kept >= 3 && !fit.UsedPrior ? SegmentFitQuality.Full : SegmentFitQuality.Partial;
        _twistObserved[s] = !fit.UsedPrior;
        _rms[s] = fit.RmsResidualMetres;
        for (var k = start; k < end; k++)
        {
            var slot = _slot[k];
            if (slot < 0)
            {
                continue;
            }
            if (_template[k].IsValid)
            {
                _predicted[slot] = fit.Pose.Apply(_template[k]);
                if (measured[slot].IsValid)
                {
                    _deviation[slot] = (measured[slot] - _predicted[slot]).Length;
                }
            }
            else if (_quality[s] == SegmentFitQuality.Full && measured[slot].IsValid && (weights.IsEmpty || weights[slot] > 0))
            {
                Learn(k, fit.Pose.ApplyInverse(measured[slot]));
            }
        }
        return looRan;
    }

    /// <summary>The largest excess of a measured marker's deviation over its allowance (negative: all within).</summary>
    private double WorstViolation(RigidTransform pose, int measuredCount)
    {
        var worst = double.NegativeInfinity;
        for (var e = 0; e < measuredCount; e++)
        {
            if (_fitWeight[e] == 0)
            {
                continue;
            }
            var k = _fitModelIndex[e];
            var allowance = _options.MisTrackSpreads * _spread[k] + _options.MisTrackFloorMetres;
            var excess = (pose.Apply(_fitTemplate[e]) - _fitMeasured[e]).Length - allowance;
            if (excess > worst)
            {
                worst = excess;
            }
        }
        return worst;
    }

    /// <summary>
    /// The observed error of a fill: takes the next kept measured marker of segment <paramref name="s"/> in turn out
    /// of the fit and records how far its template then lands from its measurement. The fit without it is assembled
    /// exactly as a fill with that marker hidden would be (<see cref="Assemble"/>: the parent's and children's joints
    /// and the rotation prior when that leaves fewer than three), so what is observed is what a fill does. One extra
    /// Horn solve, for one segment per frame.
    /// </summary>
    private void LeaveOneOut(int s, int measuredCount, ReadOnlySpan<Vec3> measured, ReadOnlySpan<double> weights, ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> predictedWeights, Quat prior)
    {
        // The kept measured markers are the first measuredCount entries with a weight.
        var cursor = _looCursor[s];
        var e = -1;
        for (var step = 0; step < measuredCount; step++)
        {
            var candidate = (cursor + step) % measuredCount;
            if (_fitWeight[candidate] > 0)
            {
                e = candidate;
                break;
            }
        }
        if (e < 0)
        {
            return;
        }
        _looCursor[s] = e + 1;
        var modelIndex = _fitModelIndex[e];
        var slot = _slot[modelIndex];
        var target = _fitMeasured[e];
        var n = Assemble(s, measured, weights, predicted, predictedWeights, slot, prior, out var count, out _);
        if (count == 0)
        {
            return;
        }
        if (HornSolver.TrySolve(_fitTemplate.AsSpan(0, n), _fitMeasured.AsSpan(0, n), _fitWeight.AsSpan(0, n), HornOptions.WithPrior(prior), out var trial))
        {
            _looDeviation[slot] = (trial.Pose.Apply(_template[modelIndex]) - target).Length;
        }
    }

    /// <summary>
    /// Fills the fit scratch for segment <paramref name="s"/>: its trusted measured markers (all but
    /// <paramref name="excludeSlot"/> and markers already flagged mis-tracked), then, for a segment short of markers,
    /// its parent's joint centre (kept at weight 0 when it has three, so that the mis-track search can bring it in),
    /// its fully fitted children's joint centres, and, when nothing else fixes the pose, the filter's predictions.
    /// Returns the number of entries; the measured ones come first.
    /// </summary>
    private int Assemble(int s, ReadOnlySpan<Vec3> measured, ReadOnlySpan<double> weights, ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> predictedWeights,
        int excludeSlot, Quat prior, out int measuredCount, out int jointEntry)
    {
        var n = 0;
        var start = _start[s];
        var end = start + _count[s];
        for (var k = start; k < end; k++)
        {
            var slot = _slot[k];
            if (slot < 0 || slot == excludeSlot || !_template[k].IsValid || (excludeSlot >= 0 && _misTracked[slot]))
            {
                continue;
            }
            var w = weights.IsEmpty ? 1.0 : weights[slot];
            var b = measured[slot];
            if (!(w > 0) || !b.IsValid)
            {
                continue;
            }
            _fitTemplate[n] = _template[k];
            _fitMeasured[n] = b;
            _fitWeight[n] = w;
            _fitModelIndex[n] = k;
            n++;
        }
        measuredCount = n;

        var parent = _parentSegment[s];
        jointEntry = -1;
        if (parent >= 0 && _quality[parent] != SegmentFitQuality.None)
        {
            var j = _parentJoint[s];
            jointEntry = n;
            _fitTemplate[n] = _centreInChild[j];
            _fitMeasured[n] = _pose[parent].Apply(_centreInParent[j]);
            _fitWeight[n] = measuredCount < 3 ? _options.JointWeight : 0;
            _fitModelIndex[n] = -1;
            n++;
        }
        // Children are solved after their parent: their previous frame's Full pose places their joint
        // (one frame old) for a parent short of markers.
        if (measuredCount < 3)
        {
            for (var j = 0; j < _jointChild.Length; j++)
            {
                var c = _jointChild[j];
                if (_jointParent[j] != s || _quality[c] != SegmentFitQuality.Full)
                {
                    continue;
                }
                _fitTemplate[n] = _centreInParent[j];
                _fitMeasured[n] = _pose[c].Apply(_centreInChild[j]);
                _fitWeight[n] = 0.5 * _options.JointWeight;
                _fitModelIndex[n] = -1;
                n++;
            }
        }

        // Predictions only when nothing else fixes the pose: a filter prediction deep in a gap drifts.
        if (n < 3 && !prior.IsValid && !predicted.IsEmpty)
        {
            for (var k = start; k < end; k++)
            {
                var slot = _slot[k];
                if (slot < 0 || slot == excludeSlot || !_template[k].IsValid || !predicted[slot].IsValid || !(predictedWeights[slot] > 0)
                    || (measured[slot].IsValid && (weights.IsEmpty || weights[slot] > 0)))
                {
                    continue;
                }
                _fitTemplate[n] = _template[k];
                _fitMeasured[n] = predicted[slot];
                _fitWeight[n] = predictedWeights[slot];
                _fitModelIndex[n] = -1;
                n++;
            }
        }
        return n;
    }

    /// <summary>
    /// The rotation a segment is expected to have this frame (before its fit): its rotation relative to its parent
    /// when the parent is tracked, else its own last rotation, each carried on at the angular velocity it last showed
    /// between full fits (fading with time constant <see cref="PriorVelocityFadeFrames"/>);
    /// else the parent's rotation; else the identity (any twist will do as long as it is kept from frame to frame).
    /// </summary>
    private Quat Prior(int s)
    {
        var parent = _parentSegment[s];
        if (parent >= 0 && _quality[parent] != SegmentFitQuality.None && _relative[s].IsValid)
        {
            var since = Math.Min(_relativeSinceFull[s], 100_000);
            var age = Math.Min(_relativeAge[s], 100_000);
            return _pose[parent].Rotation * Extrapolate(_relative[s], _relativeStep[s], since, since + age + 1);
        }
        if (_lastAge[s] <= _options.PriorMaxAgeFrames)
        {
            var since = Math.Min(_lastSinceFull[s], 100_000);
            return Extrapolate(_lastRotation[s], _fullStep[s], since, since + _lastAge[s] + 1);
        }
        if (parent >= 0 && _quality[parent] != SegmentFitQuality.None)
        {
            return _pose[parent].Rotation;
        }
        return Quat.Identity;
    }

    /// <summary><paramref name="rotation"/> (known <paramref name="from"/> frames after the last full fit) turned on by
    /// <paramref name="step"/> (one frame's rotation, applied on the left) to <paramref name="to"/> frames after it,
    /// the rate fading exponentially from the full fit on.</summary>
    private Quat Extrapolate(Quat rotation, Quat step, int from, int to)
    {
        var tau = PriorVelocityFadeFrames;
        if (!rotation.IsValid || !step.IsValid || !(tau > 0) || to <= from)
        {
            return rotation;
        }
        var amount = tau * (Math.Exp(-from / tau) - Math.Exp(-to / tau));
        return amount <= 1e-9 ? rotation : (Power(step, amount) * rotation).Normalized();
    }

    /// <summary>The rotation <paramref name="q"/> taken <paramref name="t"/> times (its angle scaled by t).</summary>
    private static Quat Power(Quat q, double t)
    {
        var c = HornSolver.Canonical(q.Normalized());
        var v = Math.Sqrt(c.X * c.X + c.Y * c.Y + c.Z * c.Z);
        if (v < 1e-12)
        {
            return Quat.Identity;
        }
        var half = Math.Atan2(v, c.W) * t;
        var k = Math.Sin(half) / v;
        return new Quat(c.X * k, c.Y * k, c.Z * k, Math.Cos(half));
    }

    private static double Angle(Quat a, Quat b)
    {
        var r = a.Conjugate() * b;
        return 2 * Math.Atan2(Math.Sqrt(r.X * r.X + r.Y * r.Y + r.Z * r.Z), Math.Abs(r.W));
    }

    private void ClearFlags(int measuredCount)
    {
        for (var e = 0; e < measuredCount; e++)
        {
            _misTracked[_slot[_fitModelIndex[e]]] = false;
        }
    }

    private void Learn(int k, Vec3 local)
    {
        var n = ++_learnCount[k];
        var delta = local - _learnMean[k];
        _learnMean[k] += delta / n;
        _learnM2[k] += Vec3.Dot(delta, local - _learnMean[k]);
        if (n >= _options.LearnSamples)
        {
            _template[k] = _learnMean[k];
            _spread[k] = Math.Max(Math.Sqrt(_learnM2[k] / n), 0.0005);
        }
    }
}
