namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// Options of <see cref="Evaluator"/>. Gap lengths in frames of the evaluated take; distances in
/// millimetres or metres as named. Immutable.
/// </summary>
public sealed record EvaluationOptions
{
    /// <summary>Scenarios to run, in report order. Default: all five.</summary>
    public IReadOnlyList<Scenario> Scenarios { get; init; } = ScenarioNames.All;

    /// <summary>Gap lengths in frames for the gap scenarios (single, segment, multi).</summary>
    public IReadOnlyList<int> GapsFrames { get; init; } = [6, 12, 30, 60, 120, 240];

    /// <summary>Seed of the trial placement; the same seed gives the same corrupted takes.</summary>
    public int Seed { get; init; } = 1;

    /// <summary>The first seconds of the take are never corrupted (filters settle, references have history).</summary>
    public double UntouchedSeconds { get; init; } = 2;

    /// <summary>Trials per scenario and gap length; 0 picks a default: single max(40, markers) so every
    /// marker is hidden at least once, segment max(40, 2 x segments), multi 40, spike 60, swap 40.</summary>
    public int TrialsPerGap { get; init; }

    /// <summary>Marker index groups for the segment scenario; null: <see cref="MarkerGrouping.Resolve"/>
    /// (names of Plug-in Gait / Conventional 39 or Motive Baseline, else clustering by distance variance).</summary>
    public IReadOnlyList<IReadOnlyList<int>>? Segments { get; init; }

    /// <summary>Fraction of the markers hidden together in the multi scenario.</summary>
    public double MultiFraction { get; init; } = 0.3;

    /// <summary>Smallest spike displacement, millimetres.</summary>
    public double MinSpikeMm { get; init; } = 30;

    /// <summary>Largest spike displacement, millimetres.</summary>
    public double MaxSpikeMm { get; init; } = 150;

    /// <summary>Shortest spike, frames.</summary>
    public int MinSpikeFrames { get; init; } = 1;

    /// <summary>Longest spike, frames.</summary>
    public int MaxSpikeFrames { get; init; } = 10;

    /// <summary>Shortest swap, frames.</summary>
    public int MinSwapFrames { get; init; } = 20;

    /// <summary>Longest swap, frames.</summary>
    public int MaxSwapFrames { get; init; } = 100;

    /// <summary>Only markers closer than this (metres) when the swap starts are swapped.</summary>
    public double MaxSwapDistanceMetres { get; init; } = 0.15;

    /// <summary>Clean frames kept after every trial before the next one (and before the take's end), seconds.
    /// Trials in one corrupted take never overlap in time.</summary>
    public double TrialSpacingSeconds { get; init; } = 0.5;

    /// <summary>A clean sample the repair moved by more than this (millimetres), or emptied, counts as changed.</summary>
    public double ChangedThresholdMm { get; init; } = 1.0;
}
