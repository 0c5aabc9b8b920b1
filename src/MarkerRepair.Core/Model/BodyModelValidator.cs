using System.Globalization;
using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Model;

/// <summary>Checks a body model definition and derives its tree and bones; errors name the JSON field.</summary>
internal static class BodyModelValidator
{
    public static BodyModelTopology Validate(IReadOnlyList<BodySegment> segments, IReadOnlyList<BodyJoint> joints, string source, Dictionary<string, int> segmentIndex)
    {
        if (segments.Count == 0)
        {
            throw new BodyModelException(source, "segments", "at least one segment is needed");
        }
        var markerNames = new HashSet<string>(StringComparer.Ordinal);
        for (var s = 0; s < segments.Count; s++)
        {
            var seg = segments[s];
            var path = Path("segments", s);
            if (seg is null)
            {
                throw new BodyModelException(source, path, "missing segment");
            }
            if (string.IsNullOrWhiteSpace(seg.Name))
            {
                throw new BodyModelException(source, path + ".name", "a segment needs a non-empty name");
            }
            if (!segmentIndex.TryAdd(seg.Name, s))
            {
                throw new BodyModelException(source, path + ".name", $"duplicate segment name '{seg.Name}' (also segments[{segmentIndex[seg.Name]}])");
            }
            if (seg.Markers is null)
            {
                throw new BodyModelException(source, path + ".markers", "missing marker list");
            }
            for (var m = 0; m < seg.Markers.Count; m++)
            {
                var mk = seg.Markers[m];
                var mpath = path + Path(".markers", m);
                if (mk is null || string.IsNullOrWhiteSpace(mk.Name))
                {
                    throw new BodyModelException(source, mpath + ".name", "a marker needs a non-empty name");
                }
                if (!markerNames.Add(mk.Name))
                {
                    throw new BodyModelException(source, mpath + ".name", $"marker '{mk.Name}' is listed in more than one place (a marker belongs to one segment)");
                }
                if (!IsFiniteOrMissing(mk.LocalPositionMetres))
                {
                    throw new BodyModelException(source, mpath + ".position", "needs three finite numbers (or null when not calibrated)");
                }
                if (!(double.IsNaN(mk.SpreadMetres) || (mk.SpreadMetres >= 0 && double.IsFinite(mk.SpreadMetres))))
                {
                    throw new BodyModelException(source, mpath + ".spread", "must be a finite number >= 0");
                }
            }
        }

        var n = segments.Count;
        var parentSegment = new int[n];
        var parentJoint = new int[n];
        Array.Fill(parentSegment, -1);
        Array.Fill(parentJoint, -1);
        var children = new List<int>[n];
        for (var i = 0; i < n; i++)
        {
            children[i] = [];
        }
        for (var j = 0; j < joints.Count; j++)
        {
            var joint = joints[j];
            var path = Path("joints", j);
            if (joint is null)
            {
                throw new BodyModelException(source, path, "missing joint");
            }
            var p = Lookup(joint.Parent, path + ".parent", source, segmentIndex);
            var c = Lookup(joint.Child, path + ".child", source, segmentIndex);
            if (p == c)
            {
                throw new BodyModelException(source, path + ".child", $"a joint joins two different segments ('{joint.Child}' twice)");
            }
            if (parentSegment[c] >= 0)
            {
                throw new BodyModelException(source, path + ".child", $"segment '{joint.Child}' already has a parent joint (joints[{parentJoint[c]}]): a skeleton is a tree");
            }
            if (!joint.CentreInParentMetres.IsValid)
            {
                throw new BodyModelException(source, path + ".centreInParent", "needs three finite numbers");
            }
            if (!joint.CentreInChildMetres.IsValid)
            {
                throw new BodyModelException(source, path + ".centreInChild", "needs three finite numbers");
            }
            parentSegment[c] = p;
            parentJoint[c] = j;
            children[p].Add(c);
        }

        // Root-first order; segments never reached sit on a cycle.
        var order = new List<int>(n);
        var queue = new Queue<int>();
        for (var i = 0; i < n; i++)
        {
            if (parentSegment[i] < 0)
            {
                queue.Enqueue(i);
            }
        }
        while (queue.Count > 0)
        {
            var u = queue.Dequeue();
            order.Add(u);
            foreach (var v in children[u])
            {
                queue.Enqueue(v);
            }
        }
        if (order.Count != n)
        {
            for (var i = 0; i < n; i++)
            {
                if (!order.Contains(i))
                {
                    throw new BodyModelException(source, Path("joints", parentJoint[i]), $"the joints form a cycle through segment '{segments[i].Name}'");
                }
            }
        }

        var bones = new List<BodyBone>();
        for (var s = 0; s < n; s++)
        {
            var name = segments[s].Name;
            var distal = new List<int>();
            for (var j = 0; j < joints.Count; j++)
            {
                if (segmentIndex[joints[j].Parent] == s)
                {
                    distal.Add(j);
                }
            }
            if (parentJoint[s] >= 0)
            {
                var pj = joints[parentJoint[s]];
                foreach (var d in distal)
                {
                    bones.Add(new BodyBone(name, pj.Name, joints[d].Name, (joints[d].CentreInParentMetres - pj.CentreInChildMetres).Length));
                }
            }
            else
            {
                for (var a = 0; a < distal.Count; a++)
                {
                    for (var b = a + 1; b < distal.Count; b++)
                    {
                        bones.Add(new BodyBone(name, joints[distal[a]].Name, joints[distal[b]].Name,
                            (joints[distal[b]].CentreInParentMetres - joints[distal[a]].CentreInParentMetres).Length));
                    }
                }
            }
        }
        return new BodyModelTopology(parentSegment, parentJoint, [.. order], bones);
    }

    private static int Lookup(string? name, string path, string source, Dictionary<string, int> segmentIndex)
    {
        if (string.IsNullOrWhiteSpace(name))
        {
            throw new BodyModelException(source, path, "needs a segment name");
        }
        if (!segmentIndex.TryGetValue(name, out var i))
        {
            throw new BodyModelException(source, path, $"no segment named '{name}'");
        }
        return i;
    }

    private static bool IsFiniteOrMissing(Vec3 v) =>
        v.IsValid || (double.IsNaN(v.X) && double.IsNaN(v.Y) && double.IsNaN(v.Z));

    private static string Path(string name, int index) => name + "[" + index.ToString(CultureInfo.InvariantCulture) + "]";
}
