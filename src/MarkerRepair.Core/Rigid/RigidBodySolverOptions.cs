namespace MarkerRepair.Core.Rigid;

/// <summary>Options of <see cref="RigidBodySolver"/>. Lengths in metres. Immutable.</summary>
internal sealed record RigidBodySolverOptions
{
    public static readonly RigidBodySolverOptions Default = new();

    /// <summary>A marker further from its template prediction than MisTrackSpreads x spread + MisTrackFloorMetres is a mis-track.</summary>
    public double MisTrackSpreads { get; init; } = 5.0;

    /// <summary>Added to the spread allowance: the noise the calibration did not see.</summary>
    public double MisTrackFloorMetres { get; init; } = 0.008;

    /// <summary>Spread assumed for a marker whose model gives none.</summary>
    public double DefaultSpreadMetres { get; init; } = 0.002;

    /// <summary>Weight of a neighbour's joint centre when it completes a segment with fewer than three markers.</summary>
    public double JointWeight { get; init; } = 0.5;

    /// <summary>A segment whose fit has an RMS residual above this (after rejecting mis-tracks) is not tracked.</summary>
    public double MaxFitRmsMetres { get; init; } = 0.015;

    /// <summary>Samples needed before a marker without a calibrated position (hand-edited model) joins the fits.</summary>
    public int LearnSamples { get; init; } = 60;

    /// <summary>Frames after which a segment's last rotation no longer serves as a prior.</summary>
    public int PriorMaxAgeFrames { get; init; } = 240;
}
