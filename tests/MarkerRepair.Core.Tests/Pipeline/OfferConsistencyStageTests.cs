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

    private static void Predict(RepairContext context, Vec3 at, double sd)
    {
        context.PredictedPosition[0] = at;
        context.PredictedSd[0] = (float)sd;
    }

    [Fact]
    public void TwoOffersFarApart_TheFilterSidingWithOne_TheOtherIsBroughtBackToTheLimit()
    {
        // A donor fill at the truth (10 mm per axis) and a skeleton fill 600 mm off (55 mm per axis), as C7 on the serve.
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.055, SampleProvenance.Skeleton);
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
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.055, SampleProvenance.Skeleton);
        var before = context.OfferPosition[0];
        var beforeSd = context.OfferSd[0];
        Predict(context, new Vec3(0.3, 0, 0), 0.02);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
        Assert.Equal(beforeSd, context.OfferSd[0]);
    }

    [Fact]
    public void TwoOffersWithinTheTrigger_AreAveragedAsBefore_WhateverTheFilterSays()
    {
        // 5 sd apart (squared per axis over summed variance: 25/3 ... well under 36): two estimates erring to opposite
        // sides are best averaged.
        var context = Context();
        context.OfferEstimate(0, new Vec3(-0.02, 0, 0), 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.03, 0, 0), 0.010, SampleProvenance.Skeleton);
        var before = context.OfferPosition[0];
        Predict(context, new Vec3(-0.02, 0, 0), 0.001);

        new OfferConsistencyStage().Process(new MarkerFrame(1), context);

        Assert.Equal(before, context.OfferPosition[0]);
    }

    [Fact]
    public void WithoutAPrediction_TwoOffersAreLeftAlone()
    {
        var context = Context();
        context.OfferEstimate(0, Vec3.Zero, 0.010, SampleProvenance.RigidBody);
        context.OfferEstimate(0, new Vec3(0.6, 0, 0), 0.055, SampleProvenance.Skeleton);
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
