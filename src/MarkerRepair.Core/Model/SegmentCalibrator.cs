using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Model;

/// <summary>
/// Builds a segment's marker model by generalised Procrustes analysis: the template starts as the
/// markers' offsets at the reference frame (the sampled frame where most of them are present), each
/// frame is fitted by Horn and the markers mapped back into the segment's frame, and the template
/// becomes their mean, re-centred on its centroid, a few times over. The local frame thus has its
/// origin at the template centroid and (almost exactly) the take's axes at the reference frame.
/// Calibration time only.
/// </summary>
internal static class SegmentCalibrator
{
    private const int Iterations = 3;

    public static SegmentCalibration Calibrate(Take take, int[] markers, ReadOnlySpan<int> frames)
    {
        var k = markers.Length;
        var cal = new SegmentCalibration(markers, frames.Length);
        var measured = new Vec3[k];

        // Reference frame: most markers present.
        var refIndex = -1;
        var refCount = 0;
        for (var s = 0; s < frames.Length; s++)
        {
            var c = 0;
            for (var i = 0; i < k; i++)
            {
                if (take.Get(frames[s], markers[i]).IsValid)
                {
                    c++;
                }
            }
            if (c > refCount)
            {
                refCount = c;
                refIndex = s;
            }
        }
        if (refIndex < 0)
        {
            return cal;
        }
        cal.ReferenceFrame = frames[refIndex];
        Load(take, frames[refIndex], markers, measured);
        var centre = Centroid(measured);
        for (var i = 0; i < k; i++)
        {
            cal.Template[i] = measured[i].IsValid ? measured[i] - centre : Vec3.Missing;
        }
        if (k < 3)
        {
            CalibrateSmall(take, markers, frames, cal);
            return cal;
        }

        var sum = new Vec3[k];
        var count = new int[k];
        var squares = new double[k];
        for (var iteration = 0; iteration <= Iterations; iteration++)
        {
            Array.Clear(sum);
            Array.Clear(count);
            Array.Clear(squares);
            var fitted = 0;
            for (var s = 0; s < frames.Length; s++)
            {
                Load(take, frames[s], markers, measured);
                if (!HornSolver.TrySolve(cal.Template, measured, [], out var fit))
                {
                    cal.Poses[s] = RigidTransform.Missing;
                    continue;
                }
                fitted++;
                cal.Poses[s] = fit.Pose;
                for (var i = 0; i < k; i++)
                {
                    if (!measured[i].IsValid)
                    {
                        continue;
                    }
                    sum[i] += fit.Pose.ApplyInverse(measured[i]);
                    count[i]++;
                    if (cal.Template[i].IsValid)
                    {
                        squares[i] += (fit.Pose.Apply(cal.Template[i]) - measured[i]).LengthSquared;
                    }
                }
            }
            if (fitted == 0)
            {
                return cal;
            }
            if (iteration == Iterations)
            {
                for (var i = 0; i < k; i++)
                {
                    cal.Spread[i] = count[i] > 0 && cal.Template[i].IsValid ? Math.Sqrt(squares[i] / count[i]) : double.NaN;
                }
                break;
            }
            for (var i = 0; i < k; i++)
            {
                cal.Template[i] = count[i] > 0 ? sum[i] / count[i] : Vec3.Missing;
            }
            var c = Centroid(cal.Template);
            for (var i = 0; i < k; i++)
            {
                cal.Template[i] -= c;
            }
        }
        cal.Posable = true;
        cal.ReferencePose = cal.Poses[refIndex];
        return cal;
    }

    /// <summary>One or two markers: a line template of the mean distance along the reference direction.</summary>
    private static void CalibrateSmall(Take take, int[] markers, ReadOnlySpan<int> frames, SegmentCalibration cal)
    {
        if (markers.Length == 1)
        {
            cal.Template[0] = Vec3.Zero;
            cal.Spread[0] = 0;
            cal.ReferencePose = new RigidTransform(Quat.Identity, take.Get(cal.ReferenceFrame, markers[0]));
            return;
        }
        double mean = 0, m2 = 0;
        var n = 0;
        var direction = Vec3.Missing;
        var referenceCentre = Vec3.Missing;
        foreach (var f in frames)
        {
            var a = take.Get(f, markers[0]);
            var b = take.Get(f, markers[1]);
            if (!a.IsValid || !b.IsValid)
            {
                continue;
            }
            if (!direction.IsValid)
            {
                direction = (b - a).Normalized();
                referenceCentre = 0.5 * (a + b);
                cal.ReferenceFrame = f;
            }
            var d = (b - a).Length;
            n++;
            var delta = d - mean;
            mean += delta / n;
            m2 += delta * (d - mean);
        }
        if (n == 0)
        {
            return;
        }
        cal.Template[0] = direction * (-0.5 * mean);
        cal.Template[1] = direction * (0.5 * mean);
        cal.Spread[0] = cal.Spread[1] = Math.Sqrt(m2 / n) / 2;
        cal.ReferencePose = new RigidTransform(Quat.Identity, referenceCentre);
    }

    private static void Load(Take take, int frame, int[] markers, Vec3[] into)
    {
        var row = take.Frame(frame);
        for (var i = 0; i < markers.Length; i++)
        {
            into[i] = row[markers[i]];
        }
    }

    private static Vec3 Centroid(ReadOnlySpan<Vec3> points)
    {
        var s = Vec3.Zero;
        var n = 0;
        foreach (var p in points)
        {
            if (p.IsValid)
            {
                s += p;
                n++;
            }
        }
        return n == 0 ? Vec3.Zero : s / n;
    }
}
