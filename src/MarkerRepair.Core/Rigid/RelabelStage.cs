using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// The relabelling stage (<see cref="FrameStagePoint.Identify"/>): when a frame carries anonymous markers
/// (NatNet unlabeled markers, <c>Unlabeled NNNN</c> columns), they are matched to the missing labelled
/// markers. For a marker whose segment has two or more known points this frame (its other measured markers,
/// and the joint centres of the previous frame), a candidate is judged by the paper's criterion: how well its
/// distances to those points match the marker model's (rotation-free, so it holds however long the marker was
/// hidden); elsewhere by its distance to the filter's prediction. Candidates outside the gate are ignored, and
/// an optimal assignment decides when several compete. A matched anonymous marker becomes that marker's
/// measurement (<see cref="RepairContext.Relabel"/>; the detect stage still gates it) and leaves the frame's
/// anonymous list. Works without a model too (filter predictions only). Allocation-free per frame; not thread-safe.
/// </summary>
public sealed class RelabelStage : IFrameStage
{
    private const double PredictionTieBreak = 0.01;
    private const int MaxKnown = 16;

    private readonly RigidBodyStageOptions _options;
    private readonly RigidBodyStage? _rigid;
    private readonly MarkerRelabeller _relabeller;
    private readonly int _n;
    private readonly int _maxAnonymous;

    // Model, flat by segment; per layout slot its model index.
    private readonly int[] _start;
    private readonly int[] _count;
    private readonly int[] _slot;
    private readonly Vec3[] _template;
    private readonly double[] _spread;
    private readonly int[] _segmentOfSlot;
    private readonly int[] _modelIndexOfSlot;
    private readonly int[] _jointParent;
    private readonly int[] _jointChild;
    private readonly Vec3[] _centreInParent;
    private readonly Vec3[] _centreInChild;

    // Per frame.
    private readonly int[] _rowMarker;
    private readonly int[] _columnAnonymous;
    private readonly double[] _cost;
    private readonly double[] _unmatched;
    private readonly int[] _match;
    private readonly bool[] _anonymousUsed;
    private readonly Vec3[] _knownPoint;
    private readonly double[] _knownDistance;

    /// <summary>Creates the stage.</summary>
    /// <param name="model">A body model for the distance criterion, or null to use the filter's predictions only.</param>
    /// <param name="markerNames">The session's marker labels, in slot order.</param>
    /// <param name="options">Gates (the relabel options of <see cref="RigidBodyStageOptions"/>), or null for the defaults.</param>
    /// <param name="rigid">The session's rigid-body stage on the same model (for last frame's joint centres), or null.</param>
    /// <param name="maxAnonymous">Most anonymous markers considered per frame.</param>
    public RelabelStage(BodyModel? model, IReadOnlyList<string> markerNames, RigidBodyStageOptions? options = null, RigidBodyStage? rigid = null, int maxAnonymous = 64)
    {
        ArgumentNullException.ThrowIfNull(markerNames);
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(maxAnonymous);
        _options = options ?? RigidBodyStageOptions.Default;
        _rigid = rigid;
        _n = markerNames.Count;
        _maxAnonymous = maxAnonymous;
        _relabeller = new MarkerRelabeller(_n, maxAnonymous);
        _rowMarker = new int[_n];
        _columnAnonymous = new int[maxAnonymous];
        _cost = new double[_n * maxAnonymous];
        _unmatched = new double[_n];
        _match = new int[_n];
        _anonymousUsed = new bool[maxAnonymous];
        _knownPoint = new Vec3[MaxKnown];
        _knownDistance = new double[MaxKnown];

        var slotOf = new Dictionary<string, int>(StringComparer.Ordinal);
        for (var i = 0; i < _n; i++)
        {
            slotOf.TryAdd(markerNames[i], i);
        }
        _segmentOfSlot = new int[_n];
        _modelIndexOfSlot = new int[_n];
        Array.Fill(_segmentOfSlot, -1);
        Array.Fill(_modelIndexOfSlot, -1);
        var segments = model?.Segments.Count ?? 0;
        _start = new int[segments];
        _count = new int[segments];
        var total = 0;
        for (var s = 0; s < segments; s++)
        {
            total += model!.Segments[s].Markers.Count;
        }
        _slot = new int[total];
        _template = new Vec3[total];
        _spread = new double[total];
        var k = 0;
        for (var s = 0; s < segments; s++)
        {
            _start[s] = k;
            _count[s] = model!.Segments[s].Markers.Count;
            foreach (var m in model.Segments[s].Markers)
            {
                _slot[k] = slotOf.TryGetValue(m.Name, out var slot) ? slot : -1;
                _template[k] = m.LocalPositionMetres;
                _spread[k] = double.IsNaN(m.SpreadMetres) ? 0.002 : m.SpreadMetres;
                if (_slot[k] >= 0)
                {
                    _segmentOfSlot[_slot[k]] = s;
                    _modelIndexOfSlot[_slot[k]] = k;
                }
                k++;
            }
        }
        var joints = model?.Joints.Count ?? 0;
        _jointParent = new int[joints];
        _jointChild = new int[joints];
        _centreInParent = new Vec3[joints];
        _centreInChild = new Vec3[joints];
        for (var j = 0; j < joints; j++)
        {
            _jointParent[j] = model!.IndexOfSegment(model.Joints[j].Parent);
            _jointChild[j] = model.IndexOfSegment(model.Joints[j].Child);
            _centreInParent[j] = model.Joints[j].CentreInParentMetres;
            _centreInChild[j] = model.Joints[j].CentreInChildMetres;
        }
    }

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.Identify;

    /// <summary>Labelled markers given back in the last frame.</summary>
    public int LastMatched { get; private set; }

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(frame);
        ArgumentNullException.ThrowIfNull(context);
        LastMatched = 0;
        if (frame.AnonymousCount == 0)
        {
            return;
        }
        var anonymous = frame.AnonymousPositions;
        var columns = 0;
        for (var a = 0; a < anonymous.Length && columns < _maxAnonymous; a++)
        {
            if (anonymous[a].IsValid)
            {
                _columnAnonymous[columns++] = a;
            }
        }
        var status = context.Status;
        var rows = 0;
        for (var i = 0; i < _n; i++)
        {
            if (status[i] == MeasurementStatus.Missing && FillRow(i, rows, columns, anonymous, context))
            {
                _rowMarker[rows++] = i;
            }
        }
        if (rows == 0 || columns == 0)
        {
            return;
        }
        var matched = _relabeller.MatchCosts(_cost.AsSpan(0, rows * columns), rows, columns, _unmatched, _match);
        if (matched == 0)
        {
            return;
        }
        var count = Math.Min(anonymous.Length, _maxAnonymous);
        Array.Clear(_anonymousUsed, 0, count);
        for (var r = 0; r < rows; r++)
        {
            var c = _match[r];
            if (c < 0)
            {
                continue;
            }
            var a = _columnAnonymous[c];
            if (context.Relabel(_rowMarker[r], anonymous[a]))
            {
                _anonymousUsed[a] = true;
                LastMatched++;
            }
        }
        for (var a = count - 1; a >= 0; a--)
        {
            if (_anonymousUsed[a])
            {
                frame.RemoveAnonymousAt(a);
            }
        }
    }

    /// <inheritdoc />
    public void Reset() => LastMatched = 0;

    /// <summary>Fills cost row <paramref name="row"/> for missing marker <paramref name="i"/>; false when it has no criterion.</summary>
    private bool FillRow(int i, int row, int columns, ReadOnlySpan<Vec3> anonymous, RepairContext context)
    {
        var known = KnownPoints(i, context);
        var prediction = context.PredictedPositions[i];
        var sd = context.PredictedSdMetres[i];
        var maxGate = _options.RelabelMaxGateMetres;
        var costs = _cost.AsSpan(row * columns, columns);
        if (known >= 2)
        {
            var k = _modelIndexOfSlot[i];
            var gate = _options.RelabelGateSpreads * _spread[k] + _options.RelabelGateFloorMetres;
            var any = false;
            for (var c = 0; c < columns; c++)
            {
                var x = anonymous[_columnAnonymous[c]];
                double sum = 0;
                for (var p = 0; p < known; p++)
                {
                    var e = (x - _knownPoint[p]).Length - _knownDistance[p];
                    sum += e * e;
                }
                var r2 = sum / known;
                if (r2 > gate * gate)
                {
                    costs[c] = double.PositiveInfinity;
                    continue;
                }
                var tie = prediction.IsValid ? Math.Min((x - prediction).LengthSquared, maxGate * maxGate) : maxGate * maxGate;
                costs[c] = r2 + PredictionTieBreak * tie;
                any = true;
            }
            _unmatched[row] = gate * gate + PredictionTieBreak * maxGate * maxGate;
            return any;
        }
        if (!prediction.IsValid || !(sd >= 0))
        {
            return false;
        }
        var g = Math.Clamp(_options.RelabelGateSigmas * sd, _options.RelabelGateFloorMetres, maxGate);
        var found = false;
        for (var c = 0; c < columns; c++)
        {
            var d2 = (anonymous[_columnAnonymous[c]] - prediction).LengthSquared;
            costs[c] = d2 <= g * g ? d2 : double.PositiveInfinity;
            found |= d2 <= g * g;
        }
        _unmatched[row] = g * g;
        return found;
    }

    /// <summary>The points of marker i's segment known this frame, with the model's distances to the marker.</summary>
    private int KnownPoints(int i, RepairContext context)
    {
        var s = _segmentOfSlot[i];
        var k = _modelIndexOfSlot[i];
        if (s < 0 || !_template[k].IsValid)
        {
            return 0;
        }
        var ti = _template[k];
        var n = 0;
        var raw = context.Measurements;
        var status = context.Status;
        for (var m = _start[s]; m < _start[s] + _count[s] && n < MaxKnown; m++)
        {
            var slot = _slot[m];
            if (m == k || slot < 0 || !_template[m].IsValid || status[slot] == MeasurementStatus.Missing || !raw[slot].IsValid)
            {
                continue;
            }
            _knownPoint[n] = raw[slot];
            _knownDistance[n] = (ti - _template[m]).Length;
            n++;
        }
        if (_rigid is not null)
        {
            var centres = _rigid.JointCentres;
            for (var j = 0; j < _jointParent.Length && n < MaxKnown; j++)
            {
                if (!centres[j].IsValid || (_jointParent[j] != s && _jointChild[j] != s))
                {
                    continue;
                }
                var local = _jointParent[j] == s ? _centreInParent[j] : _centreInChild[j];
                _knownPoint[n] = centres[j];
                _knownDistance[n] = (ti - local).Length;
                n++;
            }
        }
        return n;
    }
}
