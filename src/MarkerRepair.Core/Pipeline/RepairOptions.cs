using System.Globalization;
using MarkerRepair.Core.Filtering;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// The tunable constants of a repair session, in physical units (millimetres and seconds where a user
/// sets them; the session converts to metres once). Immutable; share one instance between sessions and
/// threads freely. <see cref="Validate"/> (called by the session and <see cref="TakeRepairer"/>) throws
/// <see cref="ArgumentOutOfRangeException"/> whose <c>ParamName</c> is the offending property.
/// <para>
/// How the defaults were chosen. <see cref="KalmanNoiseEstimator"/> on the shared tennis serve (Motive,
/// 50 Hz, 39 markers) gives a measurement noise of 0.08 mm and an r.m.s. frame-to-frame acceleration of
/// 9.8 m/s^2 (99th percentile 30 m/s^2; wrist and elbow peaks above 300 m/s^2); on 120 Hz synthetic takes
/// with 0.5 mm noise it recovers 0.50 mm. R defaults to 0.5 mm (a typical calibrated system; the take's own
/// noise is lower, which only widens the gate) and sigmaA starts at 10 m/s^2 and then follows each marker.
/// The jump, gate and fade constants were set with the realtime repair of the tennis serve and of 120 Hz
/// synthetic takes (walking and in place) with gaps of 6 to 240 frames, 30 to 150 mm spikes of 1 to 10
/// frames and swaps of nearby markers: no clean synthetic sample changed, spikes corrected to about
/// 10 mm r.m.s. at 120 Hz, swaps undone to 1 mm, gap errors below both hold-last and constant-velocity
/// extrapolation on the synthetic takes. The tennis serve's "clean" data itself holds 100 to 150 mm
/// tracking glitches (Derrick:RELB frames 190 and 195 to 197, Derrick:RUPA 193 to 196), which the
/// estimator flags as jumps.
/// </para>
/// </summary>
public sealed record RepairOptions
{
    /// <summary>The defaults.</summary>
    public static RepairOptions Default { get; } = new();

    /// <summary>
    /// Measurement noise R per axis, mm^2 (default 0.25: 0.5 mm standard deviation, the noise of a
    /// calibrated optical system; the filter's gate and the velocity weights depend on it).
    /// </summary>
    public double MeasurementVarianceMm2 { get; init; } = 0.25;

    /// <summary>
    /// Process noise: standard deviation of the (piecewise white) acceleration per axis, mm/s^2, that a
    /// newly seen marker starts with (and keeps, when <see cref="AdaptiveProcessNoise"/> is off).
    /// <c>Q = sigmaA^2 G G^T</c> with <c>G = [dt^2/2, dt]</c>. Default 10000 (10 m/s^2: between a pelvis
    /// marker's r.m.s. acceleration, about 1 m/s^2, and a wrist's in a tennis serve, tens of m/s^2).
    /// </summary>
    public double AccelerationSdMmPerS2 { get; init; } = 10000;

    /// <summary>
    /// When true (default), each marker's sigmaA follows its own recent sampled accelerations (fast rise,
    /// slow release over <see cref="AccelerationReleaseSeconds"/>, never below
    /// <see cref="MinAccelerationSdMmPerS2"/>): tight gates on slow markers, wide ones on fast markers,
    /// gap uncertainty at each marker's pace.
    /// </summary>
    public bool AdaptiveProcessNoise { get; init; } = true;

    /// <summary>Floor of the adaptive sigmaA per axis, mm/s^2. Default 1000 (1 m/s^2).</summary>
    public double MinAccelerationSdMmPerS2 { get; init; } = 1000;

    /// <summary>Time constant with which the adaptive sigmaA relaxes after a burst, seconds. Default 1.</summary>
    public double AccelerationReleaseSeconds { get; init; } = 1.0;

    /// <summary>
    /// The paper's piecewise velocity: the velocity pseudo-measurement is <c>(x_t - x_{t-k}) / (k dt)</c> from
    /// accepted samples k frames apart. 0 = no pseudo-measurement (the filter's own velocity), 1 = from
    /// consecutive frames (the paper's counter-example), k &gt; 1 = sampled. Default 4. Measured: within a Kalman
    /// filter that already weighs every position by its noise, k = 0, 1, 4 and 8 fill gaps to within 3 % of each
    /// other (the pseudo-measurement is weighted by its own noise, 2 r / T^2, and lag, sigmaA^2 T^2 / 4), so the
    /// paper's sampled velocity is kept as the default; <c>evaluate</c> compares them.
    /// </summary>
    public int VelocitySampleFrames { get; init; } = 4;

    /// <summary>
    /// While a marker coasts (no update on the previous frame), its velocity fades as
    /// <c>exp(-s^2 / (2 tau^2))</c>, s the time since its last update, with this tau in seconds: a short gap is
    /// the paper's constant-velocity extrapolation, a long one does not run off in a straight line.
    /// Default 0.15 s (best of 0.15, 0.25 and 0.4 s on the tennis serve and two synthetic takes);
    /// <see cref="double.PositiveInfinity"/> = the paper's pure constant velocity.
    /// </summary>
    public double CoastVelocityTimeConstantSeconds { get; init; } = 0.15;

    /// <summary>
    /// The long-term mean velocity a coasting marker relaxes to (the control input u of equation (4)) is an
    /// exponential average of its filtered velocity with this time constant, seconds: about a stride, so a
    /// walking subject's markers keep progressing through a gap while their swing is not extrapolated.
    /// Default 0 (off: relax to rest); about 1 s helps walking takes, hurts takes in place.
    /// </summary>
    public double CoastMeanVelocitySeconds { get; init; }

    /// <summary>Velocity standard deviation of a newly started filter, m/s (default 1).</summary>
    public double InitialVelocitySdMetresPerSecond { get; init; } = 1.0;

    /// <summary>
    /// Prediction horizon: a marker with no accepted measurement for more than this many frames is
    /// reported <c>Unavailable</c> (no value) instead of extrapolated further (CLI <c>--max-gap</c>). Default 240.
    /// </summary>
    public int MaxGapFrames { get; init; } = 240;

    /// <summary>
    /// Uncertainty horizon: an estimate whose per-axis standard deviation exceeds this, in metres, is
    /// reported <c>Unavailable</c> (CLI <c>--max-sd</c>). Default 0.5 m.
    /// </summary>
    public double MaxSdMetres { get; init; } = 0.5;

    /// <summary>
    /// The paper's jump test <c>|x_t - x_{t-1}| &gt; delta</c> with
    /// <c>delta = JumpMinDisplacementMetres + JumpExpectedSpeedMetresPerSecond * dt</c>: a marker that moved
    /// less than delta since the previous frame's output is never rejected. Default 5 mm.
    /// </summary>
    public double JumpMinDisplacementMetres { get; init; } = 0.005;

    /// <summary>The speed part of delta (see <see cref="JumpMinDisplacementMetres"/>), m/s; scales delta with dt
    /// so a dropped frame allows a longer step. Default 0.5 m/s.</summary>
    public double JumpExpectedSpeedMetresPerSecond { get; init; } = 0.5;

    /// <summary>
    /// Innovation gate: a measurement whose squared Mahalanobis distance to the prediction exceeds this
    /// chi-square value (3 degrees of freedom) fails the gate. Default 36 (a six-sigma ellipsoid: human
    /// motion is heavier-tailed than the Gaussian model, and a rejected clean sample costs more than a
    /// missed small spike).
    /// </summary>
    public double InnovationGateChiSquare { get; init; } = 36.0;

    /// <summary>
    /// The gate's allowance for fast markers: the innovation covariance S used by the gate (not the filter)
    /// gets <c>(GateSpeedFraction |v| dt)^2</c> per axis, |v| the predicted speed. A fast limb turns and
    /// whips in ways a constant-velocity model cannot foresee, in proportion to its speed: a wrist at 6 m/s
    /// at 50 Hz gets 12 mm more standard deviation, a walking marker at 1.2 m/s at 120 Hz 1 mm. Default 0.1.
    /// </summary>
    public double GateSpeedFraction { get; init; } = 0.1;

    /// <summary>
    /// The innovation gate's floor, as a sudden change of velocity in m/s: a measurement is never rejected
    /// when its distance to the prediction is below this times dt (how far such a change moves a marker in
    /// one frame). Default 1.5 m/s: 12.5 mm at 120 Hz, far below a 30 mm spike; 30 mm at 50 Hz, where a
    /// foot strike or a racket arm cannot be told from a spike in one frame anyway.
    /// </summary>
    public double GateFloorSpeedChangeMetresPerSecond { get; init; } = 1.5;

    /// <summary>
    /// A rejected run that continues the last accepted track (a real fast move) is accepted at its
    /// n-th measurement (minimum 2: one frame replaced by the prediction). Default 2.
    /// </summary>
    public int ReacquireFrames { get; init; } = 2;

    /// <summary>
    /// A rejected run that is a consistent step away from the track (a spike, or a prediction gone
    /// wrong) is accepted as the new track after this many frames. Default 12 (spikes last 1 to 10 frames).
    /// </summary>
    public int AcceptStepAfterFrames { get; init; } = 12;

    /// <summary>How far a rejected run may stray from a straight track and still be called consistent, metres. Default 10 mm.</summary>
    public double ReacquireToleranceMetres { get; init; } = 0.01;

    /// <summary>Detect and undo swaps of two labels (default true).</summary>
    public bool DetectSwaps { get; init; } = true;

    /// <summary>
    /// A swap that was undone in the previous frame goes on while the exchanged measurements' summed squared
    /// Mahalanobis distances to the two predictions stay below this many times the source labels' own (no gate
    /// and no jump test: in fast motion those stop telling a lasting swap from motion). At a real swap's end the
    /// source's labels fit several times better and it ends at once; the ratio carries a swap through the frames
    /// of fast motion where both fits are poor (on a development build before the geometry judge was added,
    /// <c>evaluate --scenario swap --gaps 6</c> on the tennis serve, seeds 1 to 3: with 1 a third of its swaps
    /// ended early and then kept the wrong labels, 22.6 mm RMSE; with 2, 1.6 mm). Only with a stage that knows the geometry beside the filter (the donor fill, in every session
    /// <see cref="RepairStages"/> builds for up to <see cref="RepairStages.MaxDonorFillMarkers"/> markers); the
    /// filter alone judges every frame afresh. Default 2.
    /// </summary>
    public double SwapKeepRatio { get; init; } = 2.0;

    /// <summary>
    /// Two markers that both passed their innovation gates but each moved like a jump (the paper's delta and the
    /// floor) are exchanged when the exchange fits this many times better than the source's labels (or when the
    /// geometry judge backs the exchange). After fast motion a wide gate can let the measurement a swap stole in.
    /// Only with a stage that knows the geometry, as <see cref="SwapKeepRatio"/>. Default 4.
    /// </summary>
    public double InGateSwapRatio { get; init; } = 4.0;

    /// <summary>
    /// Frames in a row in which the distances to the steadiest partners of two exchanged markers must back the
    /// source's labels before a lasting swap is ended on them (one frame of a glitch does not). Such geometry also
    /// stops a swap from starting, at once. It needs the donor fill's statistics (every session
    /// <see cref="RepairStages"/> builds for up to <see cref="RepairStages.MaxDonorFillMarkers"/> markers). Default 3.
    /// </summary>
    public int SwapVetoFrames { get; init; } = 3;

    /// <summary>
    /// Explicit smoothing of measured samples: when true, accepted measurements are replaced by the
    /// filter's estimate (realtime) or the smoother's (offline), provenance <c>Smoothed</c>. Default false:
    /// a measurement judged good passes through bit for bit.
    /// </summary>
    public bool SmoothMeasured { get; init; }

    /// <summary>
    /// When a later stage (rigid body, skeleton) wins the fusion for a marker with no accepted measurement,
    /// feed its estimate to the marker's filter as a measurement with the stage's variance, so the filter
    /// follows it through the gap. Default true.
    /// </summary>
    public bool FeedStageEstimatesToFilter { get; init; } = true;

    /// <summary>How <see cref="TakeRepairer"/> repairs a whole take (default <see cref="RepairMode.Realtime"/>);
    /// a <see cref="RepairSession"/> is always realtime.</summary>
    public RepairMode Mode { get; init; } = RepairMode.Realtime;

    /// <summary>
    /// <see cref="TakeRepairer"/>: record the rigid-body and skeleton poses the stages solved as output tracks
    /// (<see cref="Takes.Take.RigidBodies"/>: per segment a rigid body and a bone, see
    /// <see cref="RepairResult.Segments"/>). Default true; no effect without rigid-body stages or on a
    /// <see cref="RepairSession"/>.
    /// </summary>
    public bool RecordBodies { get; init; } = true;

    /// <summary>Where the time step comes from (default frame numbers and the rate).</summary>
    public RepairTimeSource TimeSource { get; init; } = RepairTimeSource.FrameNumbers;

    /// <summary>Throws <see cref="ArgumentOutOfRangeException"/> naming the first invalid property.</summary>
    public void Validate()
    {
        Positive(MeasurementVarianceMm2, nameof(MeasurementVarianceMm2));
        Positive(AccelerationSdMmPerS2, nameof(AccelerationSdMmPerS2));
        Positive(MinAccelerationSdMmPerS2, nameof(MinAccelerationSdMmPerS2));
        Positive(AccelerationReleaseSeconds, nameof(AccelerationReleaseSeconds));
        if (VelocitySampleFrames is < 0 or > 1000)
        {
            throw Bad(nameof(VelocitySampleFrames), VelocitySampleFrames, "must be 0 (off), 1 (consecutive) or a window up to 1000 frames");
        }
        if (!(CoastVelocityTimeConstantSeconds > 0))
        {
            throw Bad(nameof(CoastVelocityTimeConstantSeconds), CoastVelocityTimeConstantSeconds, "must be positive (PositiveInfinity for no decay)");
        }
        Positive(InitialVelocitySdMetresPerSecond, nameof(InitialVelocitySdMetresPerSecond));
        NonNegative(CoastMeanVelocitySeconds, nameof(CoastMeanVelocitySeconds));
        if (MaxGapFrames < 0)
        {
            throw Bad(nameof(MaxGapFrames), MaxGapFrames, "must be zero or more frames");
        }
        Positive(MaxSdMetres, nameof(MaxSdMetres), allowInfinity: true);
        NonNegative(JumpMinDisplacementMetres, nameof(JumpMinDisplacementMetres));
        NonNegative(JumpExpectedSpeedMetresPerSecond, nameof(JumpExpectedSpeedMetresPerSecond));
        Positive(InnovationGateChiSquare, nameof(InnovationGateChiSquare), allowInfinity: true);
        NonNegative(GateFloorSpeedChangeMetresPerSecond, nameof(GateFloorSpeedChangeMetresPerSecond));
        NonNegative(GateSpeedFraction, nameof(GateSpeedFraction));
        if (!(SwapKeepRatio >= 1) || double.IsInfinity(SwapKeepRatio))
        {
            throw Bad(nameof(SwapKeepRatio), SwapKeepRatio, "must be at least 1 and finite");
        }
        if (!(InGateSwapRatio >= 1) || double.IsInfinity(InGateSwapRatio))
        {
            throw Bad(nameof(InGateSwapRatio), InGateSwapRatio, "must be at least 1 and finite");
        }
        if (SwapVetoFrames < 1)
        {
            throw Bad(nameof(SwapVetoFrames), SwapVetoFrames, "must be at least 1 frame");
        }
        if (ReacquireFrames < 2)
        {
            throw Bad(nameof(ReacquireFrames), ReacquireFrames, "must be at least 2");
        }
        if (AcceptStepAfterFrames < ReacquireFrames)
        {
            throw Bad(nameof(AcceptStepAfterFrames), AcceptStepAfterFrames, "must be at least ReacquireFrames");
        }
        Positive(ReacquireToleranceMetres, nameof(ReacquireToleranceMetres));
        if (!Enum.IsDefined(Mode))
        {
            throw Bad(nameof(Mode), Mode, "unknown repair mode");
        }
        if (!Enum.IsDefined(TimeSource))
        {
            throw Bad(nameof(TimeSource), TimeSource, "unknown time source");
        }
    }

    internal KalmanSettings ToKalmanSettings() => new(
        MeasurementVarianceMm2 * 1e-6,
        AccelerationSdMmPerS2 * 1e-3 * (AccelerationSdMmPerS2 * 1e-3),
        MinAccelerationSdMmPerS2 * 1e-3 * (MinAccelerationSdMmPerS2 * 1e-3),
        AccelerationReleaseSeconds,
        AdaptiveProcessNoise,
        VelocitySampleFrames,
        CoastVelocityTimeConstantSeconds,
        InitialVelocitySdMetresPerSecond * InitialVelocitySdMetresPerSecond,
        CoastMeanVelocitySeconds);

    private static void Positive(double value, string name, bool allowInfinity = false)
    {
        if (!(value > 0) || (!allowInfinity && double.IsInfinity(value)))
        {
            throw Bad(name, value, "must be positive and finite");
        }
    }

    private static void NonNegative(double value, string name)
    {
        if (!(value >= 0) || double.IsInfinity(value))
        {
            throw Bad(name, value, "must be zero or positive and finite");
        }
    }

    private static ArgumentOutOfRangeException Bad(string name, object value, string reason) =>
        new(name, value, string.Create(CultureInfo.InvariantCulture, $"RepairOptions.{name} {reason}"));
}
