namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>A snapshot of a <see cref="LatencyHistogram"/>; every duration in microseconds.</summary>
/// <param name="Count">Number of values.</param>
/// <param name="MeanMicroseconds">Arithmetic mean.</param>
/// <param name="MinMicroseconds">Smallest value.</param>
/// <param name="P50Microseconds">Median (bucket midpoint, within 1.6 %).</param>
/// <param name="P99Microseconds">99th percentile.</param>
/// <param name="P999Microseconds">99.9th percentile.</param>
/// <param name="MaxMicroseconds">Largest value (exact).</param>
public readonly record struct LatencySummary(
    long Count,
    double MeanMicroseconds,
    double MinMicroseconds,
    double P50Microseconds,
    double P99Microseconds,
    double P999Microseconds,
    double MaxMicroseconds);
