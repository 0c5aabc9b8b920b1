namespace MarkerRepair.Core.Evaluation;

/// <summary>Collects per-sample errors (mm) and unfilled counts of one method on one scenario and gap.</summary>
internal sealed class ErrorAccumulator
{
    private readonly List<double> _errorsMm = [];
    private long _unfilled;
    private long _changedClean;

    public ErrorAccumulator(string method, bool isRepair)
    {
        Method = method;
        IsRepair = isRepair;
    }

    public string Method { get; }

    public bool IsRepair { get; }

    public void Add(double errorMm) => _errorsMm.Add(errorMm);

    public void AddUnfilled() => _unfilled++;

    public void AddChangedClean(long count) => _changedClean += count;

    public EvaluationRow ToRow(Scenario scenario, int gapFrames, double gapSeconds, int trials)
    {
        var n = _errorsMm.Count;
        var samples = n + _unfilled;
        double rmse = double.NaN, mean = double.NaN, p95 = double.NaN;
        if (n > 0)
        {
            var sum = 0.0;
            var sumSq = 0.0;
            foreach (var e in _errorsMm)
            {
                sum += e;
                sumSq += e * e;
            }
            rmse = Math.Sqrt(sumSq / n);
            mean = sum / n;
            p95 = Percentile(_errorsMm, 0.95);
        }
        var unfilled = samples > 0 ? (double)_unfilled / samples : double.NaN;
        return new EvaluationRow(scenario, gapFrames, gapSeconds, Method, rmse, mean, p95, samples, unfilled, trials, IsRepair ? _changedClean : null);
    }

    /// <summary>Quantile with linear interpolation between order statistics (h = (n - 1) q).</summary>
    internal static double Percentile(List<double> values, double q)
    {
        var sorted = values.ToArray();
        Array.Sort(sorted);
        var h = (sorted.Length - 1) * q;
        var lo = (int)Math.Floor(h);
        var hi = Math.Min(lo + 1, sorted.Length - 1);
        return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
    }
}
