using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Tests;

namespace MarkerRepair.Core.Tests.Rigid;

public sealed class MarkerRelabellerTests
{
    [Fact]
    public void Match_GivesEachReturningMarkerItsNearestPrediction()
    {
        var relabeller = new MarkerRelabeller(8, 8);
        Vec3[] predicted = [new(0, 0, 0), Vec3.Missing, new(1, 0, 0)];
        double[] gates = [0.03, 0.03, 0.03];
        Vec3[] anonymous = [new(1.01, 0, 0), new(5, 5, 5), new(0, 0.005, 0)];
        var result = new int[3];
        Assert.Equal(2, relabeller.Match(predicted, gates, anonymous, result));
        Assert.Equal([2, -1, 0], result);
    }

    [Fact]
    public void Match_OutsideTheGate_LeavesTheMarkerMissing()
    {
        var relabeller = new MarkerRelabeller(4, 4);
        Vec3[] predicted = [new(0, 0, 0)];
        var result = new int[1];
        Assert.Equal(0, relabeller.Match(predicted, [0.02], [new Vec3(0.05, 0, 0)], result));
        Assert.Equal(-1, result[0]);
    }

    [Fact]
    public void Match_WhenCandidatesCompete_UsesTheOptimalAssignment()
    {
        // Two labelled markers 2 cm apart, two anonymous returns between them. Greedy on marker 0 would
        // take anonymous 0 (closest to it), leaving marker 1 with a far candidate; the optimum swaps.
        var relabeller = new MarkerRelabeller(4, 4);
        Vec3[] predicted = [new(0, 0, 0), new(0.020, 0, 0)];
        double[] gates = [0.03, 0.03];
        Vec3[] anonymous = [new(0.008, 0, 0), new(-0.004, 0, 0)];
        var result = new int[2];
        Assert.Equal(2, relabeller.Match(predicted, gates, anonymous, result));
        // Costs: (0->0, 1->1) = 64 + 576 = 640; (0->1, 1->0) = 16 + 144 = 160 (x1e-6).
        Assert.Equal([1, 0], result);
    }

    [Fact]
    public void Match_WithMoreMarkersThanReturns_LeavesTheWorseOneUnmatched()
    {
        var relabeller = new MarkerRelabeller(4, 4);
        Vec3[] predicted = [new(0, 0, 0), new(0.01, 0, 0)];
        var result = new int[2];
        Assert.Equal(1, relabeller.Match(predicted, [0.05, 0.05], [new Vec3(0.009, 0, 0)], result));
        Assert.Equal([-1, 0], result);
    }

    [Fact]
    public void Match_AllocatesNothingAfterWarmUp()
    {
        var relabeller = new MarkerRelabeller(16, 16);
        var predicted = new Vec3[16];
        var anonymous = new Vec3[12];
        var gates = new double[16];
        var rng = new Random(2);
        for (var i = 0; i < 16; i++)
        {
            predicted[i] = RandomGeometry.Vector(rng, 0.1);
            gates[i] = 0.05;
        }
        for (var j = 0; j < 12; j++)
        {
            anonymous[j] = predicted[j] + RandomGeometry.Gaussian(rng, 0.01);
        }
        var result = new int[16];
        relabeller.Match(predicted, gates, anonymous, result);
        var allocated = AllocationProbe.Least(() =>
        {
            for (var i = 0; i < 100; i++)
            {
                relabeller.Match(predicted, gates, anonymous, result);
            }
        });
        Assert.Equal(0, allocated);
    }
}
