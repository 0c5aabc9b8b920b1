using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Skeleton;

/// <summary>
/// FABRIK (Aristidou and Lasenby, "FABRIK: a fast, iterative solver for the inverse kinematics
/// problem", 2011) on a chain of points joined by bones of fixed length, in place on the caller's
/// span: no allocation. Units are the caller's (metres). Thread-safe (no state).
/// </summary>
internal static class Fabrik
{
    /// <summary>
    /// Moves the joints of a chain so that its end reaches <paramref name="target"/>, keeping
    /// <paramref name="joints"/>[0] (the root) where it is and every bone length. An unreachable
    /// target gives the straight chain pointing at it.
    /// </summary>
    /// <param name="joints">n + 1 joint positions, root first; the initial guess, then the solution.</param>
    /// <param name="lengths">n bone lengths: lengths[i] between joints[i] and joints[i + 1].</param>
    /// <param name="target">Where the end joint should go.</param>
    /// <param name="tolerance">Stop when the end is this close to the target.</param>
    /// <param name="maxIterations">Iteration cap.</param>
    /// <returns>The number of iterations done; 0 for a straight (unreachable or already reached) chain.</returns>
    public static int SolveChain(Span<Vec3> joints, ReadOnlySpan<double> lengths, Vec3 target, double tolerance, int maxIterations)
    {
        var bones = lengths.Length;
        if (joints.Length != bones + 1)
        {
            throw new ArgumentException("a chain of n bones has n + 1 joints", nameof(joints));
        }
        if (bones == 0)
        {
            return 0;
        }
        var root = joints[0];
        var total = 0.0;
        for (var i = 0; i < bones; i++)
        {
            total += lengths[i];
        }
        if ((target - root).Length >= total)
        {
            // Unreachable (or exactly at full stretch): straighten toward the target.
            var direction = (target - root).Normalized();
            if (direction == Vec3.Zero)
            {
                direction = FallbackDirection(joints[bones] - root);
            }
            for (var i = 0; i < bones; i++)
            {
                joints[i + 1] = joints[i] + direction * lengths[i];
            }
            return 0;
        }
        var iterations = 0;
        while ((joints[bones] - target).Length > tolerance && iterations < maxIterations)
        {
            // Forward reaching: end to target, then each joint toward its child.
            joints[bones] = target;
            for (var i = bones - 1; i >= 0; i--)
            {
                joints[i] = Place(joints[i + 1], joints[i], lengths[i]);
            }
            // Backward reaching: root back in place, then each joint from its parent.
            joints[0] = root;
            for (var i = 0; i < bones; i++)
            {
                joints[i + 1] = Place(joints[i], joints[i + 1], lengths[i]);
            }
            iterations++;
        }
        return iterations;
    }

    /// <summary>The point at <paramref name="length"/> from <paramref name="anchor"/> toward <paramref name="toward"/>.</summary>
    public static Vec3 Place(Vec3 anchor, Vec3 toward, double length)
    {
        var d = toward - anchor;
        var r = d.Length;
        if (r < 1e-12)
        {
            return anchor + FallbackDirection(d) * length;
        }
        return anchor + d * (length / r);
    }

    private static Vec3 FallbackDirection(Vec3 hint)
    {
        var n = hint.Normalized();
        return n == Vec3.Zero ? new Vec3(1, 0, 0) : n;
    }
}
