namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// Options of <see cref="SyntheticCapture.Generate"/>. Rates of corruption are events per minute of
/// take; lengths in seconds or millimetres as named. Immutable.
/// </summary>
public sealed record SynthOptions
{
    /// <summary>Duration in seconds; the take has <c>round(Seconds * RateHz)</c> frames.</summary>
    public double Seconds { get; init; } = 60;

    /// <summary>Frame rate in Hz.</summary>
    public double RateHz { get; init; } = 120;

    /// <summary>Seed: the same seed and options give the same take, bit for bit.</summary>
    public int Seed { get; init; } = 1;

    /// <summary>When false, no corruption is applied and <see cref="SynthResult.Corrupted"/> is the very
    /// same instance as <see cref="SynthResult.Truth"/> (saves memory for long takes).</summary>
    public bool Corrupt { get; init; } = true;

    /// <summary>Measurement noise: standard deviation per coordinate, millimetres (white, Gaussian).</summary>
    public double NoiseMm { get; init; } = 0.5;

    /// <summary>Soft-tissue wobble: slow (0.3 to 1.5 Hz) smooth motion of each marker about its place on
    /// the segment, RMS of the 3-D offset in millimetres. 0 makes the segments exactly rigid (up to noise).</summary>
    public double SoftTissueMm { get; init; } = 1.0;

    /// <summary>Prefix of every marker label (Motive's asset prefix), e.g. <c>Skeleton:</c>.</summary>
    public string MarkerPrefix { get; init; } = "Skeleton:";

    /// <summary>Keep the segments' poses per frame in <see cref="SyntheticFigure"/> (13 poses a frame).</summary>
    public bool IncludePoses { get; init; } = true;

    /// <summary>No corruption starts before this many seconds.</summary>
    public double CleanLeadSeconds { get; init; } = 1.0;

    /// <summary>Single-marker occlusions per minute.</summary>
    public double OcclusionsPerMinute { get; init; } = 30;

    /// <summary>Whole-segment occlusions per minute.</summary>
    public double SegmentOcclusionsPerMinute { get; init; } = 4;

    /// <summary>Shortest occlusion, seconds.</summary>
    public double MinOcclusionSeconds { get; init; } = 0.05;

    /// <summary>Longest occlusion, seconds (lengths are log-uniform between the two).</summary>
    public double MaxOcclusionSeconds { get; init; } = 2.0;

    /// <summary>Spikes (jumps) per minute.</summary>
    public double SpikesPerMinute { get; init; } = 12;

    /// <summary>Smallest spike displacement, millimetres.</summary>
    public double MinSpikeMm { get; init; } = 30;

    /// <summary>Largest spike displacement, millimetres.</summary>
    public double MaxSpikeMm { get; init; } = 150;

    /// <summary>Shortest spike, frames.</summary>
    public int MinSpikeFrames { get; init; } = 1;

    /// <summary>Longest spike, frames.</summary>
    public int MaxSpikeFrames { get; init; } = 10;

    /// <summary>Marker swaps per minute.</summary>
    public double SwapsPerMinute { get; init; } = 3;

    /// <summary>Shortest swap, seconds.</summary>
    public double MinSwapSeconds { get; init; } = 0.2;

    /// <summary>Longest swap, seconds.</summary>
    public double MaxSwapSeconds { get; init; } = 1.5;

    /// <summary>Only markers closer than this (metres) when the swap starts are swapped.</summary>
    public double MaxSwapDistanceMetres { get; init; } = 0.15;

    /// <summary>Markers per minute that lose their label after an occlusion and return in an extra
    /// <c>Unlabeled NNNN</c> column (0: none, and the corrupted take has the truth's columns only).</summary>
    public double UnlabeledReturnsPerMinute { get; init; }
}
