using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Skeleton;

/// <summary>
/// Multi-end-effector FABRIK on a tree of points with fixed bone lengths: a forward pass from the
/// targets toward the root, averaging at branch points the positions the branches ask for, then a
/// backward pass from the pinned root. Nodes without a target below them follow the backward pass.
/// Storage is preallocated for <see cref="Capacity"/> nodes: no allocation per solve. Not thread-safe.
/// </summary>
internal sealed class FabrikTree
{
    private readonly Vec3[] _sum;
    private readonly int[] _count;
    private readonly bool[] _active;

    /// <summary>Creates a solver for trees of up to <paramref name="capacity"/> nodes.</summary>
    public FabrikTree(int capacity)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(capacity);
        Capacity = capacity;
        _sum = new Vec3[capacity];
        _count = new int[capacity];
        _active = new bool[capacity];
    }

    /// <summary>The largest tree accepted.</summary>
    public int Capacity { get; }

    /// <summary>
    /// Solves in place. Node 0 is the root and stays where it is; every other node's parent has a
    /// smaller index.
    /// </summary>
    /// <param name="positions">Node positions: the initial guess, then the solution.</param>
    /// <param name="parent">Parent index per node (-1 for node 0).</param>
    /// <param name="lengths">Bone length from each node to its parent (lengths[0] unused).</param>
    /// <param name="targets">Target per node, NaN for none.</param>
    /// <param name="tolerance">Stop when every target is this close.</param>
    /// <param name="maxIterations">Iteration cap.</param>
    /// <returns>Iterations done.</returns>
    public int Solve(Span<Vec3> positions, ReadOnlySpan<int> parent, ReadOnlySpan<double> lengths, ReadOnlySpan<Vec3> targets, double tolerance, int maxIterations)
    {
        var n = positions.Length;
        if (n > Capacity || parent.Length < n || lengths.Length < n || targets.Length < n)
        {
            throw new ArgumentException($"tree of {n} nodes does not fit (capacity {Capacity}) or spans differ", nameof(positions));
        }
        if (n <= 1)
        {
            return 0;
        }
        for (var i = 1; i < n; i++)
        {
            if (parent[i] < 0 || parent[i] >= i)
            {
                throw new ArgumentException($"node {i}: its parent must have a smaller index", nameof(parent));
            }
        }
        // Which nodes have a target at or below them.
        Array.Clear(_active, 0, n);
        var anyTarget = false;
        for (var i = n - 1; i >= 1; i--)
        {
            if (targets[i].IsValid)
            {
                _active[i] = true;
            }
            if (_active[i])
            {
                _active[parent[i]] = true;
                anyTarget = true;
            }
        }
        var root = positions[0];
        var iterations = 0;
        if (!anyTarget)
        {
            Backward(positions, parent, lengths, root);
            return 0;
        }
        while (iterations < maxIterations && MaxTargetError(positions, targets) > tolerance)
        {
            Array.Clear(_sum, 0, n);
            Array.Clear(_count, 0, n);
            for (var i = n - 1; i >= 1; i--)
            {
                if (!_active[i])
                {
                    continue;
                }
                var reached = targets[i].IsValid ? targets[i] : (_count[i] > 0 ? _sum[i] / _count[i] : positions[i]);
                positions[i] = reached;
                var p = parent[i];
                _sum[p] += Fabrik.Place(reached, positions[p], lengths[i]);
                _count[p]++;
            }
            Backward(positions, parent, lengths, root);
            iterations++;
        }
        return iterations;
    }

    private static void Backward(Span<Vec3> positions, ReadOnlySpan<int> parent, ReadOnlySpan<double> lengths, Vec3 root)
    {
        positions[0] = root;
        for (var i = 1; i < positions.Length; i++)
        {
            positions[i] = Fabrik.Place(positions[parent[i]], positions[i], lengths[i]);
        }
    }

    private static double MaxTargetError(ReadOnlySpan<Vec3> positions, ReadOnlySpan<Vec3> targets)
    {
        var worst = 0.0;
        for (var i = 1; i < positions.Length; i++)
        {
            if (targets[i].IsValid)
            {
                var e = (positions[i] - targets[i]).Length;
                if (e > worst)
                {
                    worst = e;
                }
            }
        }
        return worst;
    }
}
