namespace MarkerRepair.Core.Evaluation.References;

/// <summary>The reference gap fillers <see cref="Evaluator"/> reports beside a repair.</summary>
internal enum ReferenceMethod
{
    /// <summary>Causal: the last measured sample, held.</summary>
    HoldLast,

    /// <summary>Causal: constant velocity from the last two measured samples.</summary>
    ConstantVelocity,

    /// <summary>Offline: a straight line between the samples either side of the gap.</summary>
    Linear,

    /// <summary>Offline: monotone piecewise cubic Hermite interpolation over all measured samples.</summary>
    Pchip,
}
