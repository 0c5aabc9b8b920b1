namespace MarkerRepair.Core.Model;

/// <summary>
/// The skeleton tree from candidate joints: a minimum spanning forest over the segments with the
/// joint residuals as edge weights (Kruskal), each tree rooted at its most central segment (least
/// total hop distance to the others; ties: most neighbours, then first). Calibration time only.
/// </summary>
internal static class SkeletonTopology
{
    /// <summary>Builds the forest.</summary>
    /// <param name="segmentCount">Number of segments.</param>
    /// <param name="edges">Candidate joints (a, b, weight).</param>
    /// <returns>Per segment its parent, -1 for roots.</returns>
    public static int[] Build(int segmentCount, IReadOnlyList<(int A, int B, double Weight)> edges)
    {
        var order = new List<(int A, int B, double Weight)>(edges);
        order.Sort(static (x, y) => x.Weight.CompareTo(y.Weight));
        var root = new int[segmentCount];
        for (var i = 0; i < segmentCount; i++)
        {
            root[i] = i;
        }
        var neighbours = new List<int>[segmentCount];
        for (var i = 0; i < segmentCount; i++)
        {
            neighbours[i] = [];
        }
        foreach (var (a, b, _) in order)
        {
            var ra = Find(root, a);
            var rb = Find(root, b);
            if (ra == rb)
            {
                continue;
            }
            root[rb] = ra;
            neighbours[a].Add(b);
            neighbours[b].Add(a);
        }

        var parent = new int[segmentCount];
        Array.Fill(parent, -2);
        var hops = new int[segmentCount];
        var queue = new Queue<int>();
        for (var start = 0; start < segmentCount; start++)
        {
            if (parent[start] != -2)
            {
                continue;
            }
            var component = Bfs(start, neighbours, hops, queue);
            var best = -1;
            var bestSum = int.MaxValue;
            foreach (var c in component)
            {
                Bfs(c, neighbours, hops, queue);
                var total = 0;
                foreach (var d in component)
                {
                    total += hops[d];
                }
                if (total < bestSum || (total == bestSum && neighbours[c].Count > neighbours[best].Count))
                {
                    bestSum = total;
                    best = c;
                }
            }
            parent[best] = -1;
            queue.Clear();
            queue.Enqueue(best);
            while (queue.Count > 0)
            {
                var u = queue.Dequeue();
                foreach (var v in neighbours[u])
                {
                    if (parent[v] == -2)
                    {
                        parent[v] = u;
                        queue.Enqueue(v);
                    }
                }
            }
        }
        return parent;
    }

    private static List<int> Bfs(int start, List<int>[] neighbours, int[] hops, Queue<int> queue)
    {
        Array.Fill(hops, -1);
        var seen = new List<int> { start };
        hops[start] = 0;
        queue.Clear();
        queue.Enqueue(start);
        while (queue.Count > 0)
        {
            var u = queue.Dequeue();
            foreach (var v in neighbours[u])
            {
                if (hops[v] < 0)
                {
                    hops[v] = hops[u] + 1;
                    seen.Add(v);
                    queue.Enqueue(v);
                }
            }
        }
        seen.Sort();
        return seen;
    }

    private static int Find(int[] root, int a)
    {
        while (root[a] != a)
        {
            root[a] = root[root[a]];
            a = root[a];
        }
        return a;
    }
}
