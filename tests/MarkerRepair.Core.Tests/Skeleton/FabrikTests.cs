using FsCheck.Xunit;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Skeleton;
using MarkerRepair.Core.Tests.Rigid;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Skeleton;

public sealed class FabrikTests
{
    [Property(MaxTest = 300)]
    public bool SolveChain_ReachableTarget_IsReached_AndBoneLengthsAreKept(int seed)
    {
        var rng = new Random(seed);
        var bones = 1 + rng.Next(7);
        var lengths = RandomLengths(rng, bones);
        var root = RandomGeometry.Vector(rng, 1);
        // A target made by a random pose of the same chain is reachable by construction.
        var target = RandomChain(rng, root, lengths)[bones];
        var joints = RandomChain(rng, root, lengths);
        var total = lengths.Sum();

        var iterations = Fabrik.SolveChain(joints, lengths, target, tolerance: 1e-4, maxIterations: 1000);

        return LengthsKept(joints, lengths, 1e-9)
            && joints[0] == root
            && ((joints[bones] - target).Length <= 1e-4 || NearDeadZone(root, target, lengths))
            && iterations <= 1000
            && total > 0;
    }

    [Property(MaxTest = 200)]
    public bool SolveChain_UnreachableTarget_GivesTheStraightChainPointingAtIt(int seed)
    {
        var rng = new Random(seed);
        var bones = 1 + rng.Next(7);
        var lengths = RandomLengths(rng, bones);
        var root = RandomGeometry.Vector(rng, 1);
        var direction = RandomGeometry.Vector(rng, 1).Normalized();
        var target = root + direction * (lengths.Sum() * (1.01 + rng.NextDouble()));
        var joints = RandomChain(rng, root, lengths);

        Fabrik.SolveChain(joints, lengths, target, 1e-6, 100);

        var along = 0.0;
        for (var i = 0; i < bones; i++)
        {
            along += lengths[i];
            if ((joints[i + 1] - (root + direction * along)).Length > 1e-9)
            {
                return false;
            }
        }
        return LengthsKept(joints, lengths, 1e-9) && joints[0] == root;
    }

    [Fact]
    public void SolveChain_TwoBones_PlacesTheMiddleJointOnTheCircleOfSolutions()
    {
        // Shoulder at the origin, wrist target 0.4 m away, bones 0.3 and 0.3: the elbow is 0.3 from both.
        Vec3[] joints = [Vec3.Zero, new(0, -0.3, 0.01), new(0, -0.6, 0)];
        double[] lengths = [0.3, 0.3];
        var target = new Vec3(0.4, 0, 0);
        Fabrik.SolveChain(joints, lengths, target, 1e-7, 200);
        Assert.Equal(0.3, joints[1].Length, 6);
        Assert.Equal(0.3, (joints[1] - target).Length, 6);
        Assert.True((joints[2] - target).Length < 1e-7);
        // It stays on the side of the initial guess (below the shoulder).
        Assert.True(joints[1].Y < 0);
    }

    [Property(MaxTest = 200)]
    public bool TreeSolve_KeepsBoneLengths_AndReachesReachableTargets(int seed)
    {
        var rng = new Random(seed);
        // A root with two chains (like a torso with two arms) and a branch without a target.
        int[] parent = [-1, 0, 1, 2, 0, 4, 5, 0, 7];
        var n = parent.Length;
        var lengths = new double[n];
        for (var i = 1; i < n; i++)
        {
            lengths[i] = 0.1 + 0.3 * rng.NextDouble();
        }
        var truth = RandomTree(rng, parent, lengths);
        var guess = RandomTree(rng, parent, lengths);
        guess[0] = truth[0];
        var targets = new Vec3[n];
        Array.Fill(targets, Vec3.Missing);
        targets[3] = truth[3];
        targets[6] = truth[6];

        var solver = new FabrikTree(16);
        solver.Solve(guess, parent, lengths, targets, 1e-4, 2000);

        for (var i = 1; i < n; i++)
        {
            if (Math.Abs((guess[i] - guess[parent[i]]).Length - lengths[i]) > 1e-9)
            {
                return false;
            }
        }
        return guess[0] == truth[0]
            && ((guess[3] - targets[3]).Length < 1e-3 || NearDeadZone(truth[0], targets[3], [lengths[1], lengths[2], lengths[3]]))
            && ((guess[6] - targets[6]).Length < 1e-3 || NearDeadZone(truth[0], targets[6], [lengths[4], lengths[5], lengths[6]]));
    }

    [Fact]
    public void SolveAndTreeSolve_AllocateNothingAfterWarmUp()
    {
        var rng = new Random(4);
        double[] lengths = [0.3, 0.25, 0.1];
        int[] parent = [-1, 0, 1, 2];
        double[] treeLengths = [0, 0.3, 0.25, 0.1];
        var targets = new Vec3[4];
        Array.Fill(targets, Vec3.Missing);
        targets[3] = new Vec3(0.3, 0.2, 0.1);
        var solver = new FabrikTree(8);
        var joints = RandomChain(rng, Vec3.Zero, lengths);
        var tree = (Vec3[])joints.Clone();
        Fabrik.SolveChain(joints, lengths, new Vec3(0.4, 0.1, 0), 1e-6, 50);
        solver.Solve(tree, parent, treeLengths, targets, 1e-6, 50);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 1000; i++)
            {
                Fabrik.SolveChain(joints, lengths, new Vec3(0.4, 0.1 + i * 1e-4, 0), 1e-6, 50);
                solver.Solve(tree, parent, treeLengths, targets, 1e-6, 50);
            }
        });
        Assert.Equal(0, allocated);
    }

    private static double[] RandomLengths(Random rng, int bones)
    {
        var lengths = new double[bones];
        for (var i = 0; i < bones; i++)
        {
            lengths[i] = 0.05 + 0.45 * rng.NextDouble();
        }
        return lengths;
    }

    private static Vec3[] RandomChain(Random rng, Vec3 root, double[] lengths)
    {
        var joints = new Vec3[lengths.Length + 1];
        joints[0] = root;
        for (var i = 0; i < lengths.Length; i++)
        {
            joints[i + 1] = joints[i] + RandomGeometry.Vector(rng, 1).Normalized() * lengths[i];
        }
        return joints;
    }

    private static Vec3[] RandomTree(Random rng, int[] parent, double[] lengths)
    {
        var p = new Vec3[parent.Length];
        p[0] = RandomGeometry.Vector(rng, 1);
        for (var i = 1; i < parent.Length; i++)
        {
            p[i] = p[parent[i]] + RandomGeometry.Vector(rng, 1).Normalized() * lengths[i];
        }
        return p;
    }

    private static bool LengthsKept(Vec3[] joints, double[] lengths, double tolerance)
    {
        for (var i = 0; i < lengths.Length; i++)
        {
            if (Math.Abs((joints[i + 1] - joints[i]).Length - lengths[i]) > tolerance)
            {
                return false;
            }
        }
        return true;
    }

    /// <summary>Targets at the edge of the reachable shell (fully stretched or folded) converge slowly:
    /// FABRIK only approaches them; such cases are within 1% of a shell boundary.</summary>
    private static bool NearDeadZone(Vec3 root, Vec3 target, double[] lengths)
    {
        var d = (target - root).Length;
        var total = lengths.Sum();
        var inner = Math.Max(0, 2 * lengths.Max() - total);
        return d > 0.99 * total || d < inner + 0.01 * total;
    }
}
