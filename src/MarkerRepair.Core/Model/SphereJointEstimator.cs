using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MathNet.Numerics.LinearAlgebra;

namespace MarkerRepair.Core.Model;

/// <summary>
/// The joint of a segment with only one or two markers to a posed parent: in the parent's frame each child
/// marker moves on a sphere about the joint, so the centre c and the radii r_i minimise
/// sum (|q - c|^2 - r_i^2)^2, a linear least-squares problem in (c, |c|^2 - r_i^2) solved with MathNet.
/// The centre is then expressed in the child's line frame (along its marker axis and radially) and
/// placed in the child's template at its reference frame. Calibration time only.
/// </summary>
internal static class SphereJointEstimator
{
    /// <summary>Fits the joint between posed parent <paramref name="parent"/> and small child <paramref name="child"/>.</summary>
    /// <returns>False with too few frames or too little motion.</returns>
    public static bool TryEstimate(Take take, ReadOnlySpan<int> frames, SegmentCalibration parent, SegmentCalibration child, out JointCentreEstimate estimate, out int referenceIndex)
    {
        estimate = default;
        referenceIndex = -1;
        var k = child.Markers.Length;
        if (k is < 1 or > 2)
        {
            return false;
        }
        var rows = new List<(Vec3 Q, int Marker)>();
        for (var s = 0; s < frames.Length; s++)
        {
            var pose = parent.Poses[s];
            if (!pose.IsValid)
            {
                continue;
            }
            var all = true;
            for (var i = 0; i < k; i++)
            {
                all &= take.Get(frames[s], child.Markers[i]).IsValid;
            }
            if (!all)
            {
                continue;
            }
            if (referenceIndex < 0)
            {
                referenceIndex = s;
            }
            for (var i = 0; i < k; i++)
            {
                rows.Add((pose.ApplyInverse(take.Get(frames[s], child.Markers[i])), i));
            }
        }
        if (rows.Count < 20 * k)
        {
            return false;
        }
        // 2 q . c - k_i = |q|^2, unknowns (cx, cy, cz, k_1 [, k_2]); centred for conditioning.
        var mean = Vec3.Zero;
        foreach (var (q, _) in rows)
        {
            mean += q;
        }
        mean /= rows.Count;
        // Normal equations (small: 3 + k unknowns); conditioning judged from their eigenvalues.
        var u = 3 + k;
        var ata = Matrix<double>.Build.Dense(u, u);
        var atb = Vector<double>.Build.Dense(u);
        Span<double> row = stackalloc double[5];
        var sums = new double[u * u];
        var rhs = new double[u];
        foreach (var (q0, marker) in rows)
        {
            var q = q0 - mean;
            row.Clear();
            row[0] = 2 * q.X;
            row[1] = 2 * q.Y;
            row[2] = 2 * q.Z;
            row[3 + marker] = -1;
            var y = q.LengthSquared;
            for (var i = 0; i < u; i++)
            {
                for (var j = i; j < u; j++)
                {
                    sums[i * u + j] += row[i] * row[j];
                }
                rhs[i] += row[i] * y;
            }
        }
        for (var i = 0; i < u; i++)
        {
            for (var j = i; j < u; j++)
            {
                ata[i, j] = ata[j, i] = sums[i * u + j];
            }
            atb[i] = rhs[i];
        }
        var evd = ata.Evd(Symmetricity.Symmetric);
        var ev = evd.EigenValues;
        var smallest = double.PositiveInfinity;
        var largest = 0.0;
        for (var i = 0; i < ev.Count; i++)
        {
            smallest = Math.Min(smallest, ev[i].Real);
            largest = Math.Max(largest, ev[i].Real);
        }
        // Too little motion: the sphere is not determined.
        if (!(smallest > 1e-10 * largest))
        {
            return false;
        }
        var x = ata.Cholesky().Solve(atb);
        var centre = new Vec3(x[0], x[1], x[2]);
        Span<double> radius = stackalloc double[2];
        for (var i = 0; i < k; i++)
        {
            radius[i] = Math.Sqrt(Math.Max(0, centre.LengthSquared - x[3 + i]));
        }
        double sum = 0;
        foreach (var (q0, i) in rows)
        {
            var e = (q0 - mean - centre).Length - radius[i];
            sum += e * e;
        }
        var rms = Math.Sqrt(sum / rows.Count);
        centre += mean;

        // The centre in the child's frame: along its marker axis and radially, averaged over the frames.
        var inChild = ChildLocal(take, frames, parent, child, centre, referenceIndex);
        if (!inChild.IsValid)
        {
            return false;
        }
        estimate = new JointCentreEstimate(centre, inChild, rms, rows.Count / k);
        return true;
    }

    /// <summary>
    /// The centre in the child's frame. The child's template is re-made at the reference frame (where the
    /// parent is posed and the child's markers present): origin at the markers' centroid, the take's axes.
    /// </summary>
    private static Vec3 ChildLocal(Take take, ReadOnlySpan<int> frames, SegmentCalibration parent, SegmentCalibration child, Vec3 centreInParent, int referenceIndex)
    {
        var refFrame = frames[referenceIndex];
        var refJoint = parent.Poses[referenceIndex].Apply(centreInParent);
        if (child.Markers.Length == 1)
        {
            var m0 = take.Get(refFrame, child.Markers[0]);
            double r = 0;
            var n = 0;
            for (var s = 0; s < frames.Length; s++)
            {
                var p = take.Get(frames[s], child.Markers[0]);
                if (parent.Poses[s].IsValid && p.IsValid)
                {
                    r += (parent.Poses[s].Apply(centreInParent) - p).Length;
                    n++;
                }
            }
            child.Template[0] = Vec3.Zero;
            child.ReferenceFrame = refFrame;
            child.ReferencePose = new RigidTransform(Quat.Identity, m0);
            return (refJoint - m0).Normalized() * (r / n);
        }
        var a0 = take.Get(refFrame, child.Markers[0]);
        var b0 = take.Get(refFrame, child.Markers[1]);
        var axis = (b0 - a0).Normalized();
        var mid0 = 0.5 * (a0 + b0);
        var radial0 = refJoint - mid0 - Vec3.Dot(refJoint - mid0, axis) * axis;
        var perp = radial0.Length > 1e-9 ? radial0.Normalized() : Vec3.Cross(axis, new Vec3(1, 0, 0)).Normalized();
        double along = 0, away = 0;
        var count = 0;
        for (var s = 0; s < frames.Length; s++)
        {
            var a = take.Get(frames[s], child.Markers[0]);
            var b = take.Get(frames[s], child.Markers[1]);
            if (!parent.Poses[s].IsValid || !a.IsValid || !b.IsValid)
            {
                continue;
            }
            var u = (b - a).Normalized();
            var d = parent.Poses[s].Apply(centreInParent) - 0.5 * (a + b);
            var t = Vec3.Dot(d, u);
            along += t;
            away += (d - t * u).Length;
            count++;
        }
        var length = (child.Template[1] - child.Template[0]).Length;
        child.Template[0] = axis * (-0.5 * length);
        child.Template[1] = axis * (0.5 * length);
        child.ReferenceFrame = refFrame;
        child.ReferencePose = new RigidTransform(Quat.Identity, mid0);
        return axis * (along / count) + perp * (away / count);
    }
}
