namespace MarkerRepair.Core.Model;

/// <summary>How a body model was calibrated (informational; kept in the model file).</summary>
/// <param name="FrameRateHz">Frame rate of the take.</param>
/// <param name="FramesUsed">Frames sampled for the statistics and fits.</param>
/// <param name="SegmentThresholdMetres">The distance-std cut between rigid groups and articulated ones, metres.</param>
public sealed record CalibrationSummary(double FrameRateHz, int FramesUsed, double SegmentThresholdMetres);
