using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Pipeline;

public sealed class OfferConsistencyStageTests
{
    private const double Rate = 50;

    private static RepairContext Context()
    {
        var context = new RepairContext(["a"], RepairOptions.Default, Rate, 16) { Point = FrameStagePoint.RigidBody };
        context.ClearOffers();
        context.StatusArray[0] = MeasurementStatus.Missing;
        return context;
    }

    /// <summary>A context with a donor-like fill at the origin (10 mm per axis) and a skeleton placement 600 mm off (55 mm).</summary>
    private static RepairContext FarPair()
    {
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.055, SampleProvenance.Skeleton);
        return context;
    }

    private static void Predict(RepairContext context, Vec3 at, double sd)
    {
        context.PredictedPosition[0] = at;
        context.PredictedSd[0] = (float)sd;
    }

    [Fact]
    public void TwoOffersFarApart_TheFilterSidingWithOne_TheOtherIsBroughtBackToTheLimit()
    {
        // A donor fill at the truth (10 mm per axis) and a skeleton fill 600 mm off (55 mm per axis), as C7 on the serve.
        var context = FarPair();
        var before = context.OfferPosition[0];
        Predict(context, new Vec3(0.005, 0, 0), 0.01);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        var after = context.OfferPosition[0];
        Assert.True(before.X > 0.015, $"{before.X}"); // the plain fusion leans 18 mm towards the skeleton
        Assert.True(after.X < before.X / 3, $"{after.X} vs {before.X}");
        // Raised exactly to the limit: (0.6^2 / 3) / (0.01^2 + v) = 4.
        var v = (0.36 / 3 / OfflineEstimates.ConsistencyLimit) - 1e-4;
        var expected = 0.6 * (1 / v) / ((1 / 1e-4) + (1 / v));
        Assert.Equal(expected, after.X, 9);
        Assert.Equal(SampleProvenance.RigidBody, context.OfferSource[0]);
    }

    [Fact]
    public void TwoOffersFarApart_TheFilterBetweenThem_NothingChanges()
    {
        var context = FarPair();
        var before = context.OfferPosition[0];
        var beforeSd = context.OfferSd[0];
        Predict(context, new Vec3(0.3, 0, 0), 0.02);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
        Assert.Equal(beforeSd, context.OfferSd[0]);
    }

    [Fact]
    public void TwoOffersWithinTheTrigger_AreCombinedAsBefore_EvenWhenTheFilterSidesWithOne()
    {
        // 50 mm apart with 10 and 2 mm per axis: 8 in the test's units, over the limit (4) but under the pair trigger
        // (36). The filter sits on the first and far from the second (beyond the trigger): with the limit as the
        // trigger the second would be blamed. Two such fills, often erring to opposite sides, are left to the fusion.
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.05, 0, 0), 0.002, SampleProvenance.Skeleton);
        var before = context.OfferPosition[0];
        Predict(context, Vec3.Zero, 0.001);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
        var p = new[] { Vec3.Zero, new Vec3(0.05, 0, 0) };
        var v = new[] { 1e-4, 4e-6 };
        Assert.False(OfferConsistencyStage.JudgePair(p, v, Vec3.Zero, 0.001));
    }

    [Fact]
    public void TheFullFitThatTheFilterBacks_KeepsItsRightToOverruleTheFilter()
    {
        // A full rigid fit (first, 5 mm) and a skeleton placement 600 mm off: the skeleton is blamed, the fit keeps its mark.
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.005, SampleProvenance.RigidBody);
        context.MarkOfferFromFullFit(0);
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.055, SampleProvenance.Skeleton);
        Assert.True(context.OfferFromFullFit[0]);
        Predict(context, new Vec3(0.002, 0, 0), 0.01);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.True(context.OfferPosition[0].X < 0.005, $"{context.OfferPosition[0].X}");
        Assert.True(context.OfferFromFullFit[0]);
        Assert.Equal(SampleProvenance.RigidBody, context.OfferSource[0]);
    }

    [Fact]
    public void MoreOffersThanAreKept_LeaveTheCombinationAlone()
    {
        var context = Context();
        for (var k = 0; k < RepairContext.OfferSlots; k++)
        {
            context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        }
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.001, SampleProvenance.Skeleton);
        var before = context.OfferPosition[0];
        Predict(context, Vec3.Zero, 0.01);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
        Assert.Equal(RepairContext.OfferSlots + 1, context.SlotCount[0]);
    }

    [Fact]
    public void TheSlotsStartEmptyEveryFrame()
    {
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.MarkOfferFromFullFit(0);
        Assert.Equal(1, context.SlotCount[0]);
        Assert.Equal(0, context.FullFitSlot[0]);
        context.ClearOffers();
        Assert.Equal(0, context.SlotCount[0]);
        Assert.Equal(-1, context.FullFitSlot[0]);
    }

    [Fact]
    public void WithoutAPrediction_TwoOffersAreLeftAlone()
    {
        var context = FarPair();
        var before = context.OfferPosition[0];
        Predict(context, Vec3.Missing, double.NaN);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
    }

    [Fact]
    public void ThreeOffers_TheOneThatDisagrees_LosesItsWeight_AndNoLongerOverrulesTheFilter()
    {
        var context = Context();
        context.OfferEstimate(0, new Vec3(0.3, 0, 0), 0.005, SampleProvenance.RigidBody);
        context.MarkOfferFromFullFit(0);
        context.OfferEstimate(0, new Vec3(0.001, 0, 0), 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(-0.001, 0, 0), 0.010, SampleProvenance.Skeleton);
        Predict(context, Vec3.Missing, double.NaN);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.InRange(context.OfferPosition[0].X, -0.05, 0.05);
        Assert.False(context.OfferFromFullFit[0]);
    }

    [Fact]
    public void AConsistentPair_KeepsItsOfferBitForBit()
    {
        var context = Context();
        context.OfferEstimate(0, new Vec3(0.001, 0.002, 0.003), 0.004, SampleProvenance.RigidBody);
        context.MarkOfferFromFullFit(0);
        context.OfferEstimate(0, new Vec3(0.002, 0.001, 0.004), 0.006, SampleProvenance.Skeleton);
        var before = context.OfferPosition[0];
        var beforeSd = context.OfferSd[0];
        Predict(context, new Vec3(0.5, 0.5, 0.5), 0.001);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
        Assert.Equal(beforeSd, context.OfferSd[0]);
        Assert.True(context.OfferFromFullFit[0]);
    }
}
