using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Gives returning anonymous markers their labels back: each missing labelled marker has a predicted
/// position (from its segment's template or its filter) and a gate radius; an anonymous marker within
/// the gate is a candidate. When candidates compete, the assignment minimising the sum of squared
/// distances (an unmatched marker costing its gate squared) is found by <see cref="AssignmentSolver"/>.
/// Storage is preallocated: no allocation per frame. Not thread-safe.
/// </summary>
internal sealed class MarkerRelabeller
{
    private const double Forbidden = 1e18;

    private readonly int _maxLabelled;
    private readonly int _maxAnonymous;
    private readonly int[] _rowIndex;
    private readonly int[] _columnIndex;
    private readonly bool[] _columnUsed;
    private readonly double[] _cost;
    private readonly int[] _rowToColumn;
    private readonly AssignmentSolver _solver;

    /// <summary>Creates a relabeller for up to <paramref name="maxLabelled"/> missing labelled markers
    /// and <paramref name="maxAnonymous"/> anonymous markers per frame.</summary>
    public MarkerRelabeller(int maxLabelled, int maxAnonymous)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(maxLabelled);
        ArgumentOutOfRangeException.ThrowIfNegative(maxAnonymous);
        _maxLabelled = maxLabelled;
        _maxAnonymous = maxAnonymous;
        var size = maxLabelled + maxAnonymous;
        _rowIndex = new int[maxLabelled];
        _columnIndex = new int[maxAnonymous];
        _columnUsed = new bool[maxAnonymous];
        _cost = new double[size * size];
        _rowToColumn = new int[size];
        _solver = new AssignmentSolver(size);
    }

    /// <summary>
    /// Matches anonymous markers to labelled ones.
    /// </summary>
    /// <param name="predicted">Predicted position per labelled marker (metres); NaN for a marker that
    /// is not missing or has no prediction.</param>
    /// <param name="gateMetres">Gate radius per labelled marker, metres.</param>
    /// <param name="anonymous">Anonymous marker positions this frame, metres (NaN entries ignored).</param>
    /// <param name="labelledToAnonymous">Receives per labelled marker the index of its anonymous marker, or -1.</param>
    /// <returns>How many labelled markers were matched.</returns>
    public int Match(ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> gateMetres, ReadOnlySpan<Vec3> anonymous, Span<int> labelledToAnonymous)
    {
        if (gateMetres.Length != predicted.Length || labelledToAnonymous.Length < predicted.Length)
        {
            throw new ArgumentException("gateMetres and labelledToAnonymous must have one entry per predicted marker", nameof(gateMetres));
        }
        labelledToAnonymous[..predicted.Length].Fill(-1);

        // Candidate columns: anonymous markers inside some gate.
        var columns = 0;
        for (var j = 0; j < anonymous.Length && columns < _maxAnonymous; j++)
        {
            var a = anonymous[j];
            if (!a.IsValid)
            {
                continue;
            }
            for (var i = 0; i < predicted.Length; i++)
            {
                if (InGate(predicted[i], gateMetres[i], a))
                {
                    _columnIndex[columns++] = j;
                    break;
                }
            }
        }
        if (columns == 0)
        {
            return 0;
        }

        // Candidate rows: labelled markers with some candidate inside the gate.
        var rows = 0;
        for (var i = 0; i < predicted.Length && rows < _maxLabelled; i++)
        {
            for (var c = 0; c < columns; c++)
            {
                if (InGate(predicted[i], gateMetres[i], anonymous[_columnIndex[c]]))
                {
                    _rowIndex[rows++] = i;
                    break;
                }
            }
        }

        // Fast path: no competition (every candidate row sees one column and no column is shared).
        if (TryUncontested(predicted, gateMetres, anonymous, rows, columns, labelledToAnonymous, out var matched))
        {
            return matched;
        }

        // Square problem: real rows/columns plus dummies ("stays unmatched", costing the gate squared).
        var size = rows + columns;
        for (var r = 0; r < size; r++)
        {
            for (var c = 0; c < size; c++)
            {
                double value;
                if (r < rows && c < columns)
                {
                    var i = _rowIndex[r];
                    var d2 = (predicted[i] - anonymous[_columnIndex[c]]).LengthSquared;
                    value = d2 <= gateMetres[i] * gateMetres[i] ? d2 : Forbidden;
                }
                else if (r < rows)
                {
                    var g = gateMetres[_rowIndex[r]];
                    value = g * g;
                }
                else
                {
                    value = 0;
                }
                _cost[r * size + c] = value;
            }
        }
        _solver.Solve(_cost, size, size, _rowToColumn);
        matched = 0;
        for (var r = 0; r < rows; r++)
        {
            var c = _rowToColumn[r];
            if (c < columns && _cost[r * size + c] < Forbidden)
            {
                labelledToAnonymous[_rowIndex[r]] = _columnIndex[c];
                matched++;
            }
        }
        return matched;
    }

    /// <summary>
    /// Matches with caller-computed costs: <paramref name="cost"/> is row-major labelled x anonymous
    /// (<paramref name="rows"/> x <paramref name="columns"/>), a pair outside its gate holding
    /// <see cref="double.PositiveInfinity"/>; <paramref name="unmatchedCost"/> is per labelled marker the cost
    /// of leaving it unmatched (its gate, squared). The total cost is minimised.
    /// </summary>
    /// <returns>How many labelled markers were matched; <paramref name="labelledToAnonymous"/> gets the column or -1.</returns>
    public int MatchCosts(ReadOnlySpan<double> cost, int rows, int columns, ReadOnlySpan<double> unmatchedCost, Span<int> labelledToAnonymous)
    {
        if (rows > _maxLabelled || columns > _maxAnonymous || cost.Length < rows * columns || unmatchedCost.Length < rows || labelledToAnonymous.Length < rows)
        {
            throw new ArgumentException($"cost matrix {rows} x {columns} does not fit ({_maxLabelled} x {_maxAnonymous})", nameof(cost));
        }
        labelledToAnonymous[..rows].Fill(-1);
        // Keep only rows and columns with some finite pair.
        var r = 0;
        for (var i = 0; i < rows; i++)
        {
            for (var j = 0; j < columns; j++)
            {
                if (double.IsFinite(cost[i * columns + j]))
                {
                    _rowIndex[r++] = i;
                    break;
                }
            }
        }
        var c = 0;
        for (var j = 0; j < columns; j++)
        {
            for (var i = 0; i < rows; i++)
            {
                if (double.IsFinite(cost[i * columns + j]))
                {
                    _columnIndex[c++] = j;
                    break;
                }
            }
        }
        if (r == 0)
        {
            return 0;
        }
        var size = r + c;
        for (var a = 0; a < size; a++)
        {
            for (var b = 0; b < size; b++)
            {
                double value;
                if (a < r && b < c)
                {
                    var v = cost[_rowIndex[a] * columns + _columnIndex[b]];
                    value = double.IsFinite(v) ? v : Forbidden;
                }
                else if (a < r)
                {
                    value = unmatchedCost[_rowIndex[a]];
                }
                else
                {
                    value = 0;
                }
                _cost[a * size + b] = value;
            }
        }
        _solver.Solve(_cost, size, size, _rowToColumn);
        var matched = 0;
        for (var a = 0; a < r; a++)
        {
            var b = _rowToColumn[a];
            if (b < c && _cost[a * size + b] < Forbidden)
            {
                labelledToAnonymous[_rowIndex[a]] = _columnIndex[b];
                matched++;
            }
        }
        return matched;
    }

    private bool TryUncontested(ReadOnlySpan<Vec3> predicted, ReadOnlySpan<double> gateMetres, ReadOnlySpan<Vec3> anonymous, int rows, int columns, Span<int> result, out int matched)
    {
        matched = 0;
        Array.Clear(_columnUsed, 0, columns);
        for (var r = 0; r < rows; r++)
        {
            var i = _rowIndex[r];
            var found = -1;
            for (var c = 0; c < columns; c++)
            {
                if (InGate(predicted[i], gateMetres[i], anonymous[_columnIndex[c]]))
                {
                    if (found >= 0 || _columnUsed[c])
                    {
                        return false;
                    }
                    found = c;
                }
            }
            _columnUsed[found] = true;
            _rowToColumn[r] = found;
        }
        for (var r = 0; r < rows; r++)
        {
            result[_rowIndex[r]] = _columnIndex[_rowToColumn[r]];
            matched++;
        }
        return true;
    }

    private static bool InGate(Vec3 predicted, double gate, Vec3 candidate) =>
        predicted.IsValid && gate > 0 && (predicted - candidate).LengthSquared <= gate * gate;
}
