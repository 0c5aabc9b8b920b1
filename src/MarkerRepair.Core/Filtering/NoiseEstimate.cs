using System.Globalization;

namespace MarkerRepair.Core.Filtering;

/// <summary>
/// Measurement and process noise measured on a clean take by <see cref="KalmanNoiseEstimator"/>.
/// </summary>
/// <param name="MeasurementSdMm">Per-axis measurement noise standard deviation, mm (R = its square).</param>
/// <param name="AccelerationSdMmPerS2">Per-axis r.m.s. frame-to-frame acceleration, mm/s^2 (the process noise sigmaA).</param>
/// <param name="AccelerationP99MmPerS2">99th percentile of the per-axis acceleration magnitude, mm/s^2 (how heavy the tail is).</param>
/// <param name="Samples">Number of per-axis second differences used.</param>
public readonly record struct NoiseEstimate(double MeasurementSdMm, double AccelerationSdMmPerS2, double AccelerationP99MmPerS2, long Samples)
{
    /// <summary>Invariant-culture summary.</summary>
    public override string ToString() => string.Create(
        CultureInfo.InvariantCulture,
        $"R sd {MeasurementSdMm:F3} mm, sigmaA {AccelerationSdMmPerS2:F0} mm/s^2 (p99 {AccelerationP99MmPerS2:F0}), {Samples} samples");
}
