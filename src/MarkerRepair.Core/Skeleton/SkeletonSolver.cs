using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Skeleton;

/// <summary>
/// Places the segments that <see cref="RigidBodySolver"/> could not track this frame from their
/// neighbours. Each connected group of hidden segments becomes a tree of points (its joints, plus a
/// hub at the segment origin for segments with one or three or more joints) with the model's bone
/// lengths; the joints shared with tracked neighbours are pinned (one as the root, the others as
/// targets) and FABRIK solves the rest, starting from the pose the priors give. Each hidden segment
/// is then fitted by Horn to its joints, the twist about its bone taken from its rotation prior: the
/// filter's prediction early in a gap (if given), else the last known rotation relative to its parent,
/// else its last rotation. Its markers follow from the template. Bone lengths are kept. All storage is
/// preallocated: <see cref="Solve"/> allocates nothing. Not thread-safe.
/// </summary>
internal sealed class SkeletonSolver
{
    private const double Tolerance = 1e-4;
    private const int MaxIterations = 30;

    private readonly RigidBodySolver _rigid;
    private readonly int _segments;
    private readonly int _joints;
    private readonly int _predictionPriorMaxFrames;

    // Incident joints per segment (flat).
    private readonly int[] _incidentStart;
    private readonly int[] _incidentCount;
    private readonly int[] _incident;

    // Per segment state and output.
    private readonly RigidTransform[] _pose;
    private readonly bool[] _placed;
    private readonly bool[] _tracked;
    private readonly int[] _hiddenFrames;
    private readonly Quat[] _lastRotation;
    private readonly Quat[] _prior;
    private readonly int[] _component;
    private readonly int[] _queue;
    private readonly Quat[] _relativeHistory;
    private readonly Quat[] _laggedRelative;
    private readonly Quat[] _rotationHistory;
    private readonly Quat[] _laggedRotation;
    private long _frames;

    // Node graph: joints 0..J-1, hubs J..J+S-1.
    private readonly int[] _fabrikIndex;
    private readonly int[] _nodeOfFabrik;
    private readonly Vec3[] _known;
    private readonly Vec3[] _positions;
    private readonly int[] _parent;
    private readonly double[] _lengths;
    private readonly Vec3[] _targets;
    private readonly int[] _edgeSegment;
    private readonly int[] _hops;
    private readonly Vec3[] _guessSum;
    private readonly double[] _guessWeight;
    private readonly FabrikTree _fabrik;

    // Horn scratch and marker output.
    private readonly Vec3[] _fitTemplate;
    private readonly Vec3[] _fitPoints;
    private readonly Vec3[] _markerTemplate;
    private readonly Vec3[] _markerPredicted;
    private readonly Vec3[] _predicted;

    public SkeletonSolver(RigidBodySolver rigid, int predictionPriorMaxFrames = 12)
    {
        ArgumentNullException.ThrowIfNull(rigid);
        _rigid = rigid;
        _segments = rigid.SegmentCount;
        _joints = rigid.JointParent.Length;
        _predictionPriorMaxFrames = predictionPriorMaxFrames;
        _incidentStart = new int[_segments];
        _incidentCount = new int[_segments];
        _incident = new int[2 * _joints];
        var k = 0;
        var maxIncident = 0;
        var maxMarkers = 0;
        for (var s = 0; s < _segments; s++)
        {
            _incidentStart[s] = k;
            for (var j = 0; j < _joints; j++)
            {
                if (rigid.JointParent[j] == s || rigid.JointChild[j] == s)
                {
                    _incident[k++] = j;
                }
            }
            _incidentCount[s] = k - _incidentStart[s];
            maxIncident = Math.Max(maxIncident, _incidentCount[s]);
            maxMarkers = Math.Max(maxMarkers, rigid.MarkerCount(s));
        }
        _pose = new RigidTransform[_segments];
        _placed = new bool[_segments];
        _tracked = new bool[_segments];
        _hiddenFrames = new int[_segments];
        _lastRotation = new Quat[_segments];
        _prior = new Quat[_segments];
        _component = new int[_segments];
        _queue = new int[Math.Max(_segments, _joints + _segments)];
        _relativeHistory = new Quat[_segments * Math.Max(1, _predictionPriorMaxFrames)];
        _laggedRelative = new Quat[_segments];
        _rotationHistory = new Quat[_relativeHistory.Length];
        _laggedRotation = new Quat[_segments];
        var nodes = _joints + _segments;
        _fabrikIndex = new int[nodes];
        _nodeOfFabrik = new int[nodes];
        _known = new Vec3[nodes];
        _positions = new Vec3[nodes];
        _parent = new int[nodes];
        _lengths = new double[nodes];
        _targets = new Vec3[nodes];
        _edgeSegment = new int[nodes];
        _hops = new int[nodes];
        _guessSum = new Vec3[nodes];
        _guessWeight = new double[nodes];
        _fabrik = new FabrikTree(nodes);
        _fitTemplate = new Vec3[maxIncident + 1];
        _fitPoints = new Vec3[maxIncident + 1];
        _markerTemplate = new Vec3[Math.Max(1, maxMarkers)];
        _markerPredicted = new Vec3[Math.Max(1, maxMarkers)];
        _predicted = new Vec3[rigid.LayoutMarkerCount];
        Reset();
    }

    /// <summary>Per segment its pose this frame: the rigid fit where tracked, the skeleton's placement where
    /// <see cref="Placed"/>, Missing otherwise.</summary>
    public ReadOnlySpan<RigidTransform> Poses => _pose;

    /// <summary>Segment <paramref name="s"/> shares a joint with a segment tracked this frame.</summary>
    public bool HasTrackedNeighbour(int s)
    {
        for (var i = 0; i < _incidentCount[s]; i++)
        {
            var j = _incident[_incidentStart[s] + i];
            if (_tracked[OtherSegment(j, s)])
            {
                return true;
            }
        }
        return false;
    }

    /// <summary>Per segment: placed by the skeleton this frame (it was hidden).</summary>
    public ReadOnlySpan<bool> Placed => _placed;

    /// <summary>Per segment: consecutive frames it has not been tracked from its own markers.</summary>
    public ReadOnlySpan<int> HiddenFrames => _hiddenFrames;

    /// <summary>Per layout marker its position from its skeleton-placed segment, metres; Missing otherwise.</summary>
    public ReadOnlySpan<Vec3> Predicted => _predicted;

    public void Reset()
    {
        Array.Fill(_pose, RigidTransform.Missing);
        Array.Clear(_placed);
        Array.Clear(_hiddenFrames);
        Array.Fill(_lastRotation, Quat.Missing);
        Array.Fill(_predicted, Vec3.Missing);
        Array.Fill(_relativeHistory, Quat.Missing);
        Array.Fill(_laggedRelative, Quat.Missing);
        Array.Fill(_rotationHistory, Quat.Missing);
        Array.Fill(_laggedRotation, Quat.Missing);
        _frames = 0;
    }

    /// <summary>
    /// Solves one frame, after <see cref="RigidBodySolver.Solve"/>.
    /// </summary>
    /// <param name="predictedMarkers">Per layout marker the filter's prediction (metres) for the twist of
    /// segments hidden for a short time; empty for none.</param>
    public void Solve(ReadOnlySpan<Vec3> predictedMarkers)
    {
        if (!predictedMarkers.IsEmpty && predictedMarkers.Length != _rigid.LayoutMarkerCount)
        {
            throw new ArgumentException("one prediction per layout marker, or none", nameof(predictedMarkers));
        }
        Array.Fill(_predicted, Vec3.Missing);
        var quality = _rigid.Quality;
        var anyHidden = false;
        for (var s = 0; s < _segments; s++)
        {
            _tracked[s] = quality[s] != SegmentFitQuality.None;
            _placed[s] = false;
            _pose[s] = _tracked[s] ? _rigid.Poses[s] : RigidTransform.Missing;
            _hiddenFrames[s] = _tracked[s] ? 0 : _hiddenFrames[s] + 1;
            _component[s] = -1;
            anyHidden |= !_tracked[s];
        }
        if (anyHidden)
        {
            ComputePriors(predictedMarkers);
            var id = 0;
            for (var s = 0; s < _segments; s++)
            {
                if (!_tracked[s] && _component[s] < 0)
                {
                    PlaceComponent(s, id++);
                }
            }
        }
        var lag = Math.Max(1, _predictionPriorMaxFrames);
        var slotOfFrame = (int)(_frames++ % lag);
        for (var s = 0; s < _segments; s++)
        {
            // The rotation relative to the parent as it was a prior-horizon ago (Missing if unknown then).
            ref var history = ref _relativeHistory[s * lag + slotOfFrame];
            _laggedRelative[s] = history;
            history = _rigid.RelativeToParent(s);
            ref var own = ref _rotationHistory[s * lag + slotOfFrame];
            _laggedRotation[s] = own;
            own = _pose[s].IsValid ? _pose[s].Rotation : Quat.Missing;
            if (_pose[s].IsValid)
            {
                _lastRotation[s] = _pose[s].Rotation;
            }
            if (!_placed[s])
            {
                continue;
            }
            var start = _rigid.MarkerStart(s);
            for (var k = start; k < start + _rigid.MarkerCount(s); k++)
            {
                var slot = _rigid.SlotOfModelMarker(k);
                var t = _rigid.TemplateOf(k);
                if (slot >= 0 && t.IsValid)
                {
                    _predicted[slot] = _pose[s].Apply(t);
                }
            }
        }
    }

    /// <summary>
    /// After <see cref="Solve"/>: where the skeleton would have placed tracked segment <paramref name="s"/> had
    /// all its markers been hidden, from its tracked neighbours' joint centres, the twist from its rotation relative
    /// to its neighbours a prior-horizon ago (as stale as the prior a gap has once it outlasts the filter's prediction),
    /// pinned only by neighbours whose twist a gap of this segment would leave observed (one short of markers may owe
    /// its twist to this segment's joint: on the tennis serve a two-marker shank so pinned the thigh's knee, and the
    /// trial said 6 mm where real gaps of the thigh erred 20 to 190 mm). Only
    /// for a segment whose neighbours are all tracked (its placement then touches no other segment's state).
    /// False when it is hidden, a neighbour is not tracked, or no placement is possible. Allocation-free.
    /// </summary>
    public bool TryPlaceTracked(int s, out RigidTransform pose)
    {
        pose = RigidTransform.Missing;
        if (!_tracked[s] || _incidentCount[s] == 0)
        {
            return false;
        }
        for (var i = 0; i < _incidentCount[s]; i++)
        {
            var j = _incident[_incidentStart[s] + i];
            var other = OtherSegment(j, s);
            if (!_tracked[other])
            {
                return false;
            }
            _prior[other] = _pose[other].Rotation;
        }
        var prior = LaggedNeighbourPrior(s);
        if (!prior.IsValid)
        {
            // No relative rotation known: a gap would hold the segment's last rotation; held for a prior-horizon.
            prior = _laggedRotation[s];
        }
        if (!prior.IsValid)
        {
            return false;
        }
        var tracked = _pose[s];
        _tracked[s] = false;
        _prior[s] = prior;
        _component[s] = -1;
        _trialSegment = s;
        try
        {
            PlaceComponent(s, int.MaxValue);
            if (_placed[s])
            {
                pose = _pose[s];
            }
        }
        finally
        {
            // The solver as it was, whatever happened in the trial.
            _trialSegment = -1;
            _tracked[s] = true;
            _placed[s] = false;
            _pose[s] = tracked;
            _component[s] = -1;
        }
        return pose.IsValid;
    }

    /// <summary>Per layout marker: its template placed by <paramref name="pose"/> of segment <paramref name="s"/>
    /// (the markers of other segments untouched), metres.</summary>
    public void PlaceMarkers(int s, RigidTransform pose, Span<Vec3> output)
    {
        var start = _rigid.MarkerStart(s);
        for (var k = start; k < start + _rigid.MarkerCount(s); k++)
        {
            var slot = _rigid.SlotOfModelMarker(k);
            var t = _rigid.TemplateOf(k);
            if (slot >= 0)
            {
                output[slot] = t.IsValid ? pose.Apply(t) : Vec3.Missing;
            }
        }
    }

    /// <summary>Rotation priors of the hidden segments, parents first.</summary>
    private void ComputePriors(ReadOnlySpan<Vec3> predictedMarkers)
    {
        foreach (var s in _rigid.Order)
        {
            if (_tracked[s])
            {
                _prior[s] = _pose[s].Rotation;
                continue;
            }
            var prior = Quat.Missing;
            if (!predictedMarkers.IsEmpty && _hiddenFrames[s] <= _predictionPriorMaxFrames)
            {
                prior = PredictedRotation(s, predictedMarkers);
            }
            if (!prior.IsValid)
            {
                prior = NeighbourPrior(s);
            }
            if (!prior.IsValid)
            {
                prior = _lastRotation[s];
            }
            _prior[s] = prior;
        }
    }

    /// <summary>The mean of the rotations the neighbours imply through the last known relative rotations:
    /// the parent's (tracked or already given a prior) and each tracked child's.</summary>
    private Quat NeighbourPrior(int s)
    {
        double x = 0, y = 0, z = 0, w = 0;
        var n = 0;
        var reference = Quat.Missing;
        var p = _rigid.ParentSegment[s];
        if (p >= 0 && _prior[p].IsValid && _rigid.RelativeToParent(s).IsValid)
        {
            Accumulate(_prior[p] * _rigid.RelativeToParent(s), ref reference, ref x, ref y, ref z, ref w, ref n);
        }
        for (var i = 0; i < _incidentCount[s]; i++)
        {
            var j = _incident[_incidentStart[s] + i];
            var c = _rigid.JointChild[j];
            if (_rigid.JointParent[j] == s && _tracked[c] && _rigid.RelativeToParent(c).IsValid)
            {
                Accumulate(_pose[c].Rotation * _rigid.RelativeToParent(c).Conjugate(), ref reference, ref x, ref y, ref z, ref w, ref n);
            }
        }
        return n == 0 ? Quat.Missing : new Quat(x, y, z, w).Normalized();
    }

    /// <summary>As <see cref="NeighbourPrior"/> for a tracked segment's trial placement, all neighbours tracked,
    /// with the relative rotations of a prior-horizon ago: the twist such a placement would have once a gap
    /// has outlasted the filter's prediction.</summary>
    private Quat LaggedNeighbourPrior(int s)
    {
        double x = 0, y = 0, z = 0, w = 0;
        var n = 0;
        var reference = Quat.Missing;
        var p = _rigid.ParentSegment[s];
        if (p >= 0 && _laggedRelative[s].IsValid)
        {
            Accumulate(_pose[p].Rotation * _laggedRelative[s], ref reference, ref x, ref y, ref z, ref w, ref n);
        }
        for (var i = 0; i < _incidentCount[s]; i++)
        {
            var j = _incident[_incidentStart[s] + i];
            var c = _rigid.JointChild[j];
            if (_rigid.JointParent[j] == s && _laggedRelative[c].IsValid)
            {
                Accumulate(_pose[c].Rotation * _laggedRelative[c].Conjugate(), ref reference, ref x, ref y, ref z, ref w, ref n);
            }
        }
        return n == 0 ? Quat.Missing : new Quat(x, y, z, w).Normalized();
    }

    private static void Accumulate(Quat q, ref Quat reference, ref double x, ref double y, ref double z, ref double w, ref int n)
    {
        if (!reference.IsValid)
        {
            reference = q;
        }
        var sign = Quat.Dot(q, reference) < 0 ? -1.0 : 1.0;
        x += sign * q.X;
        y += sign * q.Y;
        z += sign * q.Z;
        w += sign * q.W;
        n++;
    }

    private Quat PredictedRotation(int s, ReadOnlySpan<Vec3> predictedMarkers)
    {
        var start = _rigid.MarkerStart(s);
        var n = 0;
        for (var k = start; k < start + _rigid.MarkerCount(s); k++)
        {
            var slot = _rigid.SlotOfModelMarker(k);
            if (slot < 0)
            {
                continue;
            }
            _markerTemplate[n] = _rigid.TemplateOf(k);
            _markerPredicted[n] = predictedMarkers[slot];
            n++;
        }
        return HornSolver.TrySolve(_markerTemplate.AsSpan(0, n), _markerPredicted.AsSpan(0, n), [], out var fit)
            ? fit.Pose.Rotation
            : Quat.Missing;
    }

    private void PlaceComponent(int seed, int id)
    {
        // Hidden segments connected to the seed through joints.
        var head = 0;
        var tail = 0;
        _queue[tail++] = seed;
        _component[seed] = id;
        while (head < tail)
        {
            var s = _queue[head++];
            for (var i = 0; i < _incidentCount[s]; i++)
            {
                var j = _incident[_incidentStart[s] + i];
                var other = OtherSegment(j, s);
                if (!_tracked[other] && _component[other] < 0)
                {
                    _component[other] = id;
                    _queue[tail++] = other;
                }
            }
        }

        // Known nodes: joints shared with tracked segments, placed by those segments.
        var nodes = _joints + _segments;
        Array.Fill(_fabrikIndex, -1);
        var root = -1;
        var top = -1;
        foreach (var s in _rigid.Order)
        {
            if (_component[s] == id)
            {
                top = s;
                break;
            }
        }
        for (var n = 0; n < nodes; n++)
        {
            _known[n] = Vec3.Missing;
        }
        for (var q = 0; q < tail; q++)
        {
            var s = _queue[q];
            for (var i = 0; i < _incidentCount[s]; i++)
            {
                var j = _incident[_incidentStart[s] + i];
                var p = _rigid.JointParent[j];
                var c = _rigid.JointChild[j];
                if (p != s && _tracked[p] && PinsJoint(p, _rigid.CentreInParent[j]))
                {
                    _known[j] = _pose[p].Apply(_rigid.CentreInParent[j]);
                }
                else if (c != s && _tracked[c] && PinsJoint(c, _rigid.CentreInChild[j]))
                {
                    _known[j] = _pose[c].Apply(_rigid.CentreInChild[j]);
                }
                if (_known[j].IsValid && (root < 0 || (s == top && _rigid.ParentJoint[s] == j)))
                {
                    root = j;
                }
            }
        }
        if (root < 0)
        {
            return; // nothing to hang the group on
        }
        for (var q = 0; q < tail; q++)
        {
            if (!_prior[_queue[q]].IsValid)
            {
                return; // a segment never seen: no orientation to start from
            }
        }

        // BFS over the node graph from the root: parents get smaller FABRIK indices.
        var count = 0;
        _fabrikIndex[root] = count;
        _nodeOfFabrik[count] = root;
        _positions[count] = _known[root];
        _parent[count] = -1;
        _lengths[count] = 0;
        _targets[count] = Vec3.Missing;
        _edgeSegment[count] = -1;
        _hops[count] = 0;
        count++;
        var h = 0;
        while (h < count)
        {
            var u = _nodeOfFabrik[h];
            var pu = _positions[h];
            if (u < _joints)
            {
                // A joint: step into each hidden segment it touches.
                Expand(u, _rigid.JointParent[u], h, pu, id, ref count);
                Expand(u, _rigid.JointChild[u], h, pu, id, ref count);
            }
            else
            {
                var s = u - _joints;
                for (var i = 0; i < _incidentCount[s]; i++)
                {
                    Link(s, u, _incident[_incidentStart[s] + i], h, pu, ref count);
                }
            }
            h++;
        }
        BlendGuessesFromTargets(count);
        _fabrik.Solve(_positions.AsSpan(0, count), _parent.AsSpan(0, count), _lengths.AsSpan(0, count), _targets.AsSpan(0, count), Tolerance, MaxIterations);

        // Each hidden segment from its points, the twist from its prior.
        for (var q = 0; q < tail; q++)
        {
            var s = _queue[q];
            var n = 0;
            for (var i = 0; i < _incidentCount[s]; i++)
            {
                var j = _incident[_incidentStart[s] + i];
                if (_fabrikIndex[j] < 0)
                {
                    continue;
                }
                _fitTemplate[n] = LocalOf(s, j);
                _fitPoints[n] = _positions[_fabrikIndex[j]];
                n++;
            }
            var hub = _joints + s;
            if (_fabrikIndex[hub] >= 0)
            {
                _fitTemplate[n] = Vec3.Zero;
                _fitPoints[n] = _positions[_fabrikIndex[hub]];
                n++;
            }
            if (HornSolver.TrySolve(_fitTemplate.AsSpan(0, n), _fitPoints.AsSpan(0, n), [], HornOptions.WithPrior(_prior[s]), out var fit))
            {
                _pose[s] = fit.Pose;
                _placed[s] = true;
            }
        }
    }

    /// <summary>From joint node <paramref name="joint"/> (FABRIK index <paramref name="from"/>) into hidden segment s.</summary>
    private void Expand(int joint, int s, int from, Vec3 position, int id, ref int count)
    {
        if (_component[s] != id)
        {
            return;
        }
        if (_incidentCount[s] == 2)
        {
            var a = _incident[_incidentStart[s]];
            var other = a == joint ? _incident[_incidentStart[s] + 1] : a;
            Add(s, joint, other, from, position, ref count);
        }
        else
        {
            Add(s, joint, _joints + s, from, position, ref count);
        }
    }

    /// <summary>From hub node of segment s to one of its joints.</summary>
    private void Link(int s, int hub, int joint, int from, Vec3 position, ref int count) => Add(s, hub, joint, from, position, ref count);

    private void Add(int s, int fromNode, int toNode, int from, Vec3 fromPosition, ref int count)
    {
        if (_fabrikIndex[toNode] >= 0)
        {
            return;
        }
        var a = LocalOf(s, fromNode);
        var b = LocalOf(s, toNode);
        _fabrikIndex[toNode] = count;
        _nodeOfFabrik[count] = toNode;
        _parent[count] = from;
        _lengths[count] = (b - a).Length;
        _positions[count] = fromPosition + _prior[s].Rotate(b - a);
        _targets[count] = toNode < _joints ? _known[toNode] : Vec3.Missing;
        _edgeSegment[count] = s;
        _hops[count] = _hops[from] + 1;
        count++;
    }

    /// <summary>
    /// The root-side guesses (forward kinematics from the root with the priors) blended with guesses
    /// walked back from each target the same way, each weighted by the inverse of its hop distance, so
    /// that a knee between a known hip and a known ankle starts between both sides' estimates.
    /// </summary>
    private void BlendGuessesFromTargets(int count)
    {
        var anyTarget = false;
        for (var i = 0; i < count; i++)
        {
            var w = i == 0 ? 1e9 : 1.0 / _hops[i];
            _guessSum[i] = _positions[i] * w;
            _guessWeight[i] = w;
            anyTarget |= i > 0 && _targets[i].IsValid;
        }
        if (!anyTarget)
        {
            return;
        }
        for (var t = 1; t < count; t++)
        {
            if (!_targets[t].IsValid)
            {
                continue;
            }
            var v = t;
            var position = _targets[t];
            var hops = 0;
            while (_parent[v] > 0)
            {
                var u = _parent[v];
                var seg = _edgeSegment[v];
                position += _prior[seg].Rotate(LocalOf(seg, _nodeOfFabrik[u]) - LocalOf(seg, _nodeOfFabrik[v]));
                hops++;
                var w = 1.0 / hops;
                _guessSum[u] += position * w;
                _guessWeight[u] += w;
                v = u;
            }
        }
        for (var i = 1; i < count; i++)
        {
            _positions[i] = _guessSum[i] / _guessWeight[i];
        }
    }

    /// <summary>
    /// Whether tracked segment <paramref name="s"/> places a joint whose centre sits at <paramref name="centre"/> in its
    /// frame: always when its fit observed its whole rotation (three or more markers, or two and a joint centre off
    /// their line); otherwise (a single marker, or two and a prior) only when the centre is within
    /// <see cref="UnrotatedJointMetres"/> of the segment's origin, since the unobserved rotation would swing a farther
    /// centre anywhere on a sphere of that radius. In a trial placement (<see cref="_trialSegment"/>) an observed rotation
    /// counts only for a segment fitted to three markers of its own, or one with another neighbour that is.
    /// </summary>
    private bool PinsJoint(int s, Vec3 centre) =>
        (_trialSegment >= 0
            ? _rigid.Quality[s] == SegmentFitQuality.Full || (_rigid.TwistObserved[s] && HasOtherFullNeighbour(s, _trialSegment))
            : _rigid.TwistObserved[s])
        || centre.Length <= UnrotatedJointMetres;

    /// <summary>The segment placed as if hidden by <see cref="TryPlaceTracked"/>, or -1 outside such a trial. In a trial a
    /// neighbour short of three markers of its own may have observed its twist only through the joint it shares with
    /// that segment, which a real gap would not give it, so it pins a joint only when another of its neighbours is
    /// fitted to three markers (whose joint completes its fit without the segment under trial), or when it is itself.</summary>
    private int _trialSegment = -1;

    /// <summary>The segment at the other end of joint <paramref name="joint"/> from segment <paramref name="s"/>.</summary>
    private int OtherSegment(int joint, int s) =>
        _rigid.JointParent[joint] == s ? _rigid.JointChild[joint] : _rigid.JointParent[joint];

    /// <summary>Segment <paramref name="s"/> has a neighbour other than <paramref name="except"/> fitted to three markers
    /// of its own, whose joint can complete a fit of two markers.</summary>
    private bool HasOtherFullNeighbour(int s, int except)
    {
        for (var i = 0; i < _incidentCount[s]; i++)
        {
            var j = _incident[_incidentStart[s] + i];
            var other = OtherSegment(j, s);
            if (other != except && _rigid.Quality[other] == SegmentFitQuality.Full)
            {
                return true;
            }
        }
        return false;
    }

    /// <summary>Largest distance from a joint centre to the origin of a segment whose rotation is not observed for the
    /// segment still to place the joint, metres.</summary>
    internal const double UnrotatedJointMetres = 0.02;

    /// <summary>A node's position in segment s's frame: a joint's centre, or the origin for the hub.</summary>
    private Vec3 LocalOf(int s, int node)
    {
        if (node >= _joints)
        {
            return Vec3.Zero;
        }
        return _rigid.JointParent[node] == s ? _rigid.CentreInParent[node] : _rigid.CentreInChild[node];
    }
}
