using System.Globalization;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Cli.Repair;

/// <summary>Scores a repaired take against the clean truth: gaps filled, corrupted samples corrected, clean samples kept.</summary>
internal sealed record TruthComparison(
    long GapSamples, long GapFilled, double GapRmseMm, double GapP95Mm,
    long CorruptSamples, double CorruptRmseBeforeMm, double CorruptRmseAfterMm,
    long CleanSamples, long CleanChanged)
{
    /// <summary>Corrupted samples are those the input has more than this far from the truth.</summary>
    public const double CorruptThresholdMm = 10;

    public static TruthComparison Compare(Take input, Take repaired, Take truth)
    {
        long gap = 0, filled = 0, corrupt = 0, clean = 0, changed = 0;
        double gapSq = 0, beforeSq = 0, afterSq = 0;
        var gapErrors = new List<double>();
        var n = Math.Min(Math.Min(input.Positions.Length, repaired.Positions.Length), truth.Positions.Length);
        for (var i = 0; i < n; i++)
        {
            var t = truth.Positions[i];
            if (!t.IsValid)
            {
                continue;
            }
            var x = input.Positions[i];
            var r = repaired.Positions[i];
            if (!x.IsValid)
            {
                gap++;
                if (r.IsValid)
                {
                    filled++;
                    var e = (r - t).Length * 1000;
                    gapSq += e * e;
                    gapErrors.Add(e);
                }
                continue;
            }
            var before = (x - t).Length * 1000;
            if (before > CorruptThresholdMm)
            {
                corrupt++;
                beforeSq += before * before;
                var after = r.IsValid ? (r - t).Length * 1000 : before;
                afterSq += after * after;
                continue;
            }
            clean++;
            if (!r.IsValid || (r - x).Length * 1000 > 1)
            {
                changed++;
            }
        }
        gapErrors.Sort();
        var p95 = gapErrors.Count == 0 ? double.NaN : gapErrors[(int)Math.Min(gapErrors.Count - 1, Math.Ceiling(0.95 * gapErrors.Count) - 1)];
        return new TruthComparison(
            gap, filled, filled == 0 ? double.NaN : Math.Sqrt(gapSq / filled), p95,
            corrupt, corrupt == 0 ? double.NaN : Math.Sqrt(beforeSq / corrupt), corrupt == 0 ? double.NaN : Math.Sqrt(afterSq / corrupt),
            clean, changed);
    }

    public string Describe(string label) => string.Create(CultureInfo.InvariantCulture,
        $"score:  {label}: gaps {GapFilled} of {GapSamples} samples filled, RMSE {GapRmseMm:0.0} mm (p95 {GapP95Mm:0.0} mm); " +
        $"jumps and swaps: {CorruptSamples} samples, RMSE {CorruptRmseBeforeMm:0.0} mm before, {CorruptRmseAfterMm:0.0} mm after; " +
        $"clean samples changed by more than 1 mm: {CleanChanged} of {CleanSamples}");
}
