namespace MarkerRepair.Core.Evaluation;

/// <summary>The method names of the references in an <see cref="EvaluationReport"/>.</summary>
public static class ReferenceNames
{
    /// <summary>Causal: the last measured sample held through the gap (for spikes and swaps: through
    /// the corrupted samples, as if a detector had flagged exactly those).</summary>
    public const string HoldLast = "hold-last";

    /// <summary>Causal: constant velocity from the last two measured samples.</summary>
    public const string ConstantVelocity = "const-velocity";

    /// <summary>Offline: straight line between the samples either side of the gap.</summary>
    public const string Linear = "linear";

    /// <summary>Offline: monotone cubic Hermite interpolation (PCHIP, Fritsch-Carlson).</summary>
    public const string Pchip = "pchip";

    /// <summary>Spike and swap: the corrupted samples as they are (no repair).</summary>
    public const string AsCorrupted = "as-corrupted";

    /// <summary>True when <paramref name="method"/> is one of the reference names.</summary>
    public static bool IsReference(string method) =>
        method is HoldLast or ConstantVelocity or Linear or Pchip or AsCorrupted;
}
