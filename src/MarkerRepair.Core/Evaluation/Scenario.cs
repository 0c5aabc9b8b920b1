namespace MarkerRepair.Core.Evaluation;

/// <summary>A corruption scenario of <see cref="Evaluator"/>.</summary>
public enum Scenario
{
    /// <summary>One marker hidden at a time, for each gap length.</summary>
    [System.Diagnostics.CodeAnalysis.SuppressMessage("Naming", "CA1720:Identifier contains type name", Justification = "The scenario is called single in the issue, the CLI and the report.")]
    Single,

    /// <summary>All markers of one body segment hidden together, for each gap length.</summary>
    Segment,

    /// <summary>A random 30% of the markers hidden together, for each gap length.</summary>
    Multi,

    /// <summary>One marker displaced by 30 to 150 mm for 1 to 10 frames.</summary>
    Spike,

    /// <summary>Two nearby markers exchanged for 20 to 100 frames.</summary>
    Swap,
}
