using MarkerRepair.Core.Model;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Model;

/// <summary>One calibrated synthetic figure shared by the tests (20 s at 120 Hz, 0.5 mm noise, 5% gaps).</summary>
internal static class CalibratedFigure
{
    private static readonly Lazy<(ArticulatedFigure Figure, Take Take, BodyModel Model)> Value = new(() =>
    {
        var figure = new ArticulatedFigure(seed: 1);
        var take = figure.MakeTake(seconds: 20, rateHz: 120, noiseSdMetres: 0.0005, gapFraction: 0.05, seed: 2);
        return (figure, take, BodyModel.Calibrate(take));
    });

    public static ArticulatedFigure Figure => Value.Value.Figure;

    public static Take Take => Value.Value.Take;

    public static BodyModel Model => Value.Value.Model;
}
