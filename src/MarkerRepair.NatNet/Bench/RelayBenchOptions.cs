using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// Options of <see cref="RelayLatencyBench.Run"/> (<c>markerrepair bench relay [--rate HZ] [--markers N]
/// [--seconds S] [--stress]</c>). Immutable; <see cref="Validate"/> names the offending property.
/// </summary>
public sealed record RelayBenchOptions
{
    /// <summary>Frame rate of the stress mode, Hz.</summary>
    public const double StressRateHz = 1000;

    /// <summary>Markers of the stress mode (six actors of 50).</summary>
    public const int StressMarkers = 300;

    /// <summary>Frames per second sent, Hz (default 240; ignored when <see cref="Stress"/>).</summary>
    public double RateHz { get; init; } = 240;

    /// <summary>Labeled markers per frame (default 50; ignored when <see cref="Stress"/>).</summary>
    public int Markers { get; init; } = 50;

    /// <summary>Measured duration, seconds (default 60), after <see cref="WarmupSeconds"/>.</summary>
    public double Seconds { get; init; } = 60;

    /// <summary>Stress mode: <see cref="StressRateHz"/> with <see cref="StressMarkers"/> markers (several actors), for drops.</summary>
    public bool Stress { get; init; }

    /// <summary>Frames sent before measuring (JIT, the frame-rate inference, socket buffers), seconds. Default 1.</summary>
    public double WarmupSeconds { get; init; } = 1;

    /// <summary>Markers per actor (one marker set each). Default 50.</summary>
    public int MarkersPerActor { get; init; } = 50;

    /// <summary>Fraction of the time each marker is hidden upstream (staggered gaps of this share of two seconds), so
    /// the repair fills markers on every frame. Default 0.05.</summary>
    public double OccludedFraction { get; init; } = 0.05;

    /// <summary>Repair tunables of the relay's processor; null: <see cref="RepairOptions.Default"/>.</summary>
    public RepairOptions? Repair { get; init; }

    /// <summary>Stages for the relay's repair sessions (rigid bodies, skeleton), as <see cref="Repair.NatNetRepairProcessor"/> takes them; null: the filter alone.</summary>
    public Func<IReadOnlyList<string>, IReadOnlyList<IFrameStage>>? StageFactory { get; init; }

    /// <summary>The rate actually used, Hz.</summary>
    public double EffectiveRateHz => Stress ? StressRateHz : RateHz;

    /// <summary>The marker count actually used.</summary>
    public int EffectiveMarkers => Stress ? StressMarkers : Markers;

    /// <summary>Throws <see cref="ArgumentOutOfRangeException"/> naming the first invalid property.</summary>
    public void Validate()
    {
        if (!(RateHz >= 1 && RateHz <= 10_000))
        {
            throw new ArgumentOutOfRangeException(nameof(RateHz), RateHz, "RelayBenchOptions.RateHz (--rate) must be between 1 and 10000 Hz");
        }
        if (Markers is < 1 or > 2000)
        {
            throw new ArgumentOutOfRangeException(nameof(Markers), Markers, "RelayBenchOptions.Markers (--markers) must be between 1 and 2000");
        }
        if (!(Seconds > 0 && Seconds <= 24 * 3600))
        {
            throw new ArgumentOutOfRangeException(nameof(Seconds), Seconds, "RelayBenchOptions.Seconds (--seconds) must be positive (at most a day)");
        }
        if (!(WarmupSeconds >= 0 && WarmupSeconds <= 600))
        {
            throw new ArgumentOutOfRangeException(nameof(WarmupSeconds), WarmupSeconds, "RelayBenchOptions.WarmupSeconds must be between 0 and 600");
        }
        if (MarkersPerActor is < 1 or > 0xFFFF)
        {
            throw new ArgumentOutOfRangeException(nameof(MarkersPerActor), MarkersPerActor, "RelayBenchOptions.MarkersPerActor must be between 1 and 65535");
        }
        if (!(OccludedFraction >= 0 && OccludedFraction < 1))
        {
            throw new ArgumentOutOfRangeException(nameof(OccludedFraction), OccludedFraction, "RelayBenchOptions.OccludedFraction must be in [0, 1)");
        }
        var frames = (EffectiveRateHz * (Seconds + WarmupSeconds)) + 1;
        if (frames > 10_000_000)
        {
            throw new ArgumentOutOfRangeException(nameof(Seconds), Seconds, "RelayBenchOptions: rate times duration is over 10 million frames");
        }
    }
}
