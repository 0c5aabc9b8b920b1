namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Tunables of <see cref="DonorFillStage"/>. Times in seconds. Immutable.
/// </summary>
public sealed record DonorFillOptions
{
    /// <summary>The defaults.</summary>
    public static DonorFillOptions Default { get; } = new();

    /// <summary>Donor markers a fill uses: the markers whose distance to the hidden one has been the most constant,
    /// among those measured now (three or more are needed). Default 4 (3 to 6 measured within 2 mm of each other
    /// on the tennis serve at 0.24 to 2 s).</summary>
    public int Donors { get; init; } = 4;

    /// <summary>Time constant of the pair-distance statistics that rank the donors, seconds. Default 2 s
    /// (1 to 4 s measured within 3 mm of each other).</summary>
    public double WindowSeconds { get; init; } = 2.0;

    /// <summary>How often each pair distance is sampled, Hz (the pairs are updated in stripes). Default 30 Hz.</summary>
    public double PairSampleRateHz { get; init; } = 30.0;

    /// <summary>Shadow fills (of markers that are measured, to calibrate the uncertainty of real fills) started per
    /// second (one every so many frames, at least every other frame). Default 30 Hz.</summary>
    public double ShadowRateHz { get; init; } = 30.0;

    /// <summary>Samples each gap-age bucket of the calibration remembers (exponentially weighted). Default 64.</summary>
    public int CalibrationMemorySamples { get; init; } = 64;

    /// <summary>Checks the values.</summary>
    public void Validate()
    {
        if (Donors < 3 || Donors > 16)
        {
            throw new ArgumentOutOfRangeException(nameof(Donors), Donors, "between 3 and 16 donors");
        }
        if (!(WindowSeconds > 0) || !double.IsFinite(WindowSeconds))
        {
            throw new ArgumentOutOfRangeException(nameof(WindowSeconds), WindowSeconds, "must be positive");
        }
        if (!(PairSampleRateHz > 0) || !double.IsFinite(PairSampleRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(PairSampleRateHz), PairSampleRateHz, "must be positive");
        }
        if (!(ShadowRateHz > 0) || !double.IsFinite(ShadowRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(ShadowRateHz), ShadowRateHz, "must be positive");
        }
        ArgumentOutOfRangeException.ThrowIfLessThan(CalibrationMemorySamples, 1);
    }
}
