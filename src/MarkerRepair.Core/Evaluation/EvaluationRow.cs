namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// One line of an <see cref="EvaluationReport"/>: the errors of one method on one scenario and gap
/// length, over the corrupted samples (hidden, displaced or swapped) whose truth is known. Errors are
/// 3-D Euclidean distances to the truth in millimetres; unfilled samples (left missing by the method)
/// are excluded from the errors and counted in <see cref="UnfilledFraction"/>. Immutable.
/// </summary>
/// <param name="Scenario">The scenario.</param>
/// <param name="GapFrames">Gap length in frames (gap scenarios); 0 for spike and swap, whose lengths vary.</param>
/// <param name="GapSeconds">Gap length in seconds; 0 for spike and swap.</param>
/// <param name="Method">A repair's name, or a reference: hold-last, const-velocity, linear, pchip, as-corrupted.</param>
/// <param name="RmseMm">Root mean square error, mm (NaN when no sample was filled).</param>
/// <param name="MeanMm">Mean error, mm (NaN when no sample was filled).</param>
/// <param name="P95Mm">95th percentile of the error, mm (linear between order statistics; NaN when none).</param>
/// <param name="Samples">Corrupted samples scored (filled plus unfilled).</param>
/// <param name="UnfilledFraction">Fraction of <paramref name="Samples"/> the method left missing (0 to 1; NaN when no samples).</param>
/// <param name="Trials">Corruptions (gaps, spikes, swaps) placed for this scenario and gap length.</param>
/// <param name="ChangedClean">For a repair: clean samples it moved by more than the threshold or emptied;
/// null for the references (they never touch a clean sample).</param>
public sealed record EvaluationRow(
    Scenario Scenario,
    int GapFrames,
    double GapSeconds,
    string Method,
    double RmseMm,
    double MeanMm,
    double P95Mm,
    long Samples,
    double UnfilledFraction,
    int Trials,
    long? ChangedClean)
{
    /// <summary>The scenario's lower-case name (single, segment, multi, spike, swap).</summary>
    public string ScenarioName => ScenarioNames.Name(Scenario);
}
