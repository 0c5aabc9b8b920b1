using FsCheck.Xunit;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class AssignmentSolverTests
{
    [Property(MaxTest = 300)]
    public bool Solve_FindsTheBruteForceOptimum(int seed)
    {
        var rng = new Random(seed);
        var rows = 1 + rng.Next(5);
        var columns = rows + rng.Next(3);
        var cost = new double[rows * columns];
        for (var i = 0; i < cost.Length; i++)
        {
            cost[i] = Math.Round(rng.NextDouble() * 100, 1);
        }
        var solver = new AssignmentSolver(8);
        var assignment = new int[rows];
        var total = solver.Solve(cost, rows, columns, assignment);

        var used = new bool[columns];
        var sum = 0.0;
        foreach (var (c, r) in assignment.Select((c, r) => (c, r)))
        {
            if (used[c])
            {
                return false;
            }
            used[c] = true;
            sum += cost[r * columns + c];
        }
        return Math.Abs(sum - total) < 1e-9 && Math.Abs(total - BruteForce(cost, rows, columns, 0, new bool[columns])) < 1e-9;
    }

    [Fact]
    public void Solve_PrefersTheGloballyCheapestPairing()
    {
        // Greedy would give row 0 column 0 (1) and then row 1 column 1 (100): 101. Optimal: 2 + 3 = 5.
        double[] cost = [1, 2, 3, 100];
        var solver = new AssignmentSolver(2);
        var assignment = new int[2];
        Assert.Equal(5, solver.Solve(cost, 2, 2, assignment));
        Assert.Equal([1, 0], assignment);
    }

    [Fact]
    public void Solve_AllocatesNothingAfterWarmUp()
    {
        var rng = new Random(1);
        var cost = new double[20 * 20];
        for (var i = 0; i < cost.Length; i++)
        {
            cost[i] = rng.NextDouble();
        }
        var solver = new AssignmentSolver(20);
        var assignment = new int[20];
        solver.Solve(cost, 20, 20, assignment);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 100; i++)
            {
                solver.Solve(cost, 20, 20, assignment);
            }
        });
        Assert.Equal(0, allocated);
    }

    private static double BruteForce(double[] cost, int rows, int columns, int row, bool[] used)
    {
        if (row == rows)
        {
            return 0;
        }
        var best = double.PositiveInfinity;
        for (var c = 0; c < columns; c++)
        {
            if (used[c])
            {
                continue;
            }
            used[c] = true;
            best = Math.Min(best, cost[row * columns + c] + BruteForce(cost, rows, columns, row + 1, used));
            used[c] = false;
        }
        return best;
    }
}
