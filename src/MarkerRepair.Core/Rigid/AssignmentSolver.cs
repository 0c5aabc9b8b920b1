namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Minimum-cost assignment (the Hungarian method in its shortest-augmenting-path form, as in
/// Jonker and Volgenant) of a rows x columns cost matrix with rows &lt;= columns, on storage
/// preallocated for a maximum size: no allocation per call. Not thread-safe (owns scratch arrays).
/// </summary>
internal sealed class AssignmentSolver
{
    private readonly double[] _u;
    private readonly double[] _v;
    private readonly double[] _minV;
    private readonly int[] _p;
    private readonly int[] _way;
    private readonly bool[] _used;

    /// <summary>Creates a solver for up to <paramref name="maxColumns"/> columns (and as many rows).</summary>
    public AssignmentSolver(int maxColumns)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(maxColumns);
        MaxSize = maxColumns;
        _u = new double[maxColumns + 1];
        _v = new double[maxColumns + 1];
        _minV = new double[maxColumns + 1];
        _p = new int[maxColumns + 1];
        _way = new int[maxColumns + 1];
        _used = new bool[maxColumns + 1];
    }

    /// <summary>The largest number of rows or columns accepted.</summary>
    public int MaxSize { get; }

    /// <summary>
    /// Assigns every row to a distinct column minimising the total cost. Costs must be finite
    /// (use a large value for forbidden pairs).
    /// </summary>
    /// <param name="cost">Row-major, <paramref name="rows"/> x <paramref name="columns"/>.</param>
    /// <param name="rows">Number of rows (at most <paramref name="columns"/>).</param>
    /// <param name="columns">Number of columns (at most <see cref="MaxSize"/>).</param>
    /// <param name="rowToColumn">Receives, per row, its column.</param>
    /// <returns>The total cost of the assignment.</returns>
    public double Solve(ReadOnlySpan<double> cost, int rows, int columns, Span<int> rowToColumn)
    {
        if (rows > columns || columns > MaxSize || cost.Length < rows * columns || rowToColumn.Length < rows)
        {
            throw new ArgumentException($"assignment of {rows} x {columns} does not fit (max {MaxSize}, rows <= columns)", nameof(cost));
        }
        if (rows == 0)
        {
            return 0;
        }
        Array.Clear(_u, 0, rows + 1);
        Array.Clear(_v, 0, columns + 1);
        Array.Clear(_p, 0, columns + 1);
        Array.Clear(_way, 0, columns + 1);
        // 1-based: p[j] = row holding column j (0 = free); column 0 is the virtual start.
        for (var i = 1; i <= rows; i++)
        {
            _p[0] = i;
            var j0 = 0;
            for (var j = 0; j <= columns; j++)
            {
                _minV[j] = double.PositiveInfinity;
                _used[j] = false;
            }
            do
            {
                _used[j0] = true;
                var i0 = _p[j0];
                var delta = double.PositiveInfinity;
                var j1 = 0;
                for (var j = 1; j <= columns; j++)
                {
                    if (_used[j])
                    {
                        continue;
                    }
                    var reduced = cost[(i0 - 1) * columns + (j - 1)] - _u[i0] - _v[j];
                    if (reduced < _minV[j])
                    {
                        _minV[j] = reduced;
                        _way[j] = j0;
                    }
                    if (_minV[j] < delta)
                    {
                        delta = _minV[j];
                        j1 = j;
                    }
                }
                for (var j = 0; j <= columns; j++)
                {
                    if (_used[j])
                    {
                        _u[_p[j]] += delta;
                        _v[j] -= delta;
                    }
                    else
                    {
                        _minV[j] -= delta;
                    }
                }
                j0 = j1;
            }
            while (_p[j0] != 0);
            do
            {
                var j1 = _way[j0];
                _p[j0] = _p[j1];
                j0 = j1;
            }
            while (j0 != 0);
        }
        var total = 0.0;
        for (var j = 1; j <= columns; j++)
        {
            if (_p[j] != 0)
            {
                rowToColumn[_p[j] - 1] = j - 1;
                total += cost[(_p[j] - 1) * columns + (j - 1)];
            }
        }
        return total;
    }
}
