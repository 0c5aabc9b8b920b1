using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// What a <see cref="RepairSession"/> shares with its stages for the current frame: the filter's
/// predictions and their uncertainty, the detect stage's verdict per marker, the (relabelled, swap-corrected)
/// measurements, and the fusion point where a stage offers an estimate with an uncertainty (the lowest
/// standard deviation wins, and the output's provenance says whose it was). Positions are metres in the
/// source's axes; standard deviations are per axis, metres. Owned by the session and valid only inside
/// <see cref="IFrameStage.Process"/>; the spans are views of preallocated arrays. Not thread-safe.
/// </summary>
public sealed class RepairContext
{
    internal readonly Vec3[] Raw;
    internal readonly MeasurementStatus[] StatusArray;
    internal readonly bool[] TrackedArray;
    internal readonly Vec3[] PredictedPosition;
    internal readonly Vec3[] PredictedVelocity;
    internal readonly float[] PredictedSd;
    internal readonly Vec3[] OfferPosition;
    internal readonly float[] OfferSd;
    internal readonly SampleProvenance[] OfferSource;
    internal readonly bool[] OfferFromFullFit;
    internal readonly bool[] ConfirmedMotion;
    internal readonly RepairEventBuffer EventBuffer;

    /// <summary>Offers kept one by one per marker (at most this many), beside their running combination, for the
    /// consistency test (<see cref="OfferConsistencyStage"/>).</summary>
    internal const int OfferSlots = 4;

    internal readonly Vec3[] SlotPosition;
    internal readonly double[] SlotSd;
    internal readonly SampleProvenance[] SlotSource;

    /// <summary>Per marker: how many offers it had this frame (all of them, though only the first
    /// <see cref="OfferSlots"/> are kept), and which kept one <see cref="MarkOfferFromFullFit"/> marked (-1: none).</summary>
    internal readonly byte[] SlotCount;
    internal readonly sbyte[] FullFitSlot;
    private readonly string[] _names;

    internal RepairContext(string[] markerNames, RepairOptions options, double frameRateHz, int eventCapacity)
    {
        _names = markerNames;
        var n = markerNames.Length;
        Options = options;
        FrameRateHz = frameRateHz;
        MeasurementSdMetres = Math.Sqrt(options.MeasurementVarianceMm2) * 1e-3;
        Raw = new Vec3[n];
        StatusArray = new MeasurementStatus[n];
        TrackedArray = new bool[n];
        PredictedPosition = new Vec3[n];
        PredictedVelocity = new Vec3[n];
        PredictedSd = new float[n];
        OfferPosition = new Vec3[n];
        OfferSd = new float[n];
        OfferSource = new SampleProvenance[n];
        OfferFromFullFit = new bool[n];
        ConfirmedMotion = new bool[n];
        EventBuffer = new RepairEventBuffer(eventCapacity);
        SlotPosition = new Vec3[n * OfferSlots];
        SlotSd = new double[n * OfferSlots];
        SlotSource = new SampleProvenance[n * OfferSlots];
        SlotCount = new byte[n];
        FullFitSlot = new sbyte[n];
    }

    /// <summary>Marker labels of the layout, in slot order.</summary>
    public IReadOnlyList<string> MarkerNames => _names;

    /// <summary>Number of labelled markers.</summary>
    public int MarkerCount => _names.Length;

    /// <summary>The session's options.</summary>
    public RepairOptions Options { get; }

    /// <summary>The nominal frame rate, Hz.</summary>
    public double FrameRateHz { get; }

    /// <summary>The measurement noise standard deviation per axis, metres (sqrt of R).</summary>
    public double MeasurementSdMetres { get; }

    /// <summary>The current frame's number.</summary>
    public long FrameNumber { get; internal set; }

    /// <summary>The current frame's time, seconds (from frame numbers or timestamps, per the options).</summary>
    public double TimeSeconds { get; internal set; }

    /// <summary>Time since the previous frame, seconds (0 on the first frame).</summary>
    public double DtSeconds { get; internal set; }

    /// <summary>The stage point being run.</summary>
    public FrameStagePoint Point { get; internal set; }

    /// <summary>Per marker: the measurement in metres after relabelling and swap correction
    /// (<see cref="Vec3.Missing"/> when none). Its verdict is in <see cref="Status"/>.</summary>
    public ReadOnlySpan<Vec3> Measurements => Raw;

    /// <summary>Per marker: the detect stage's verdict (until detection has run: Missing or Accepted by presence).</summary>
    public ReadOnlySpan<MeasurementStatus> Status => StatusArray;

    /// <summary>Per marker: true when its filter holds a state (it has been seen and not lost past the horizon).</summary>
    public ReadOnlySpan<bool> Tracked => TrackedArray;

    /// <summary>Per marker: the filter's prediction for this frame (before this frame's measurement), metres;
    /// <see cref="Vec3.Missing"/> when not tracked.</summary>
    public ReadOnlySpan<Vec3> PredictedPositions => PredictedPosition;

    /// <summary>Per marker: the filter's predicted velocity, metres per second; missing when not tracked.</summary>
    public ReadOnlySpan<Vec3> PredictedVelocities => PredictedVelocity;

    /// <summary>Per marker: per-axis standard deviation of the prediction, metres; NaN when not tracked.</summary>
    public ReadOnlySpan<float> PredictedSdMetres => PredictedSd;

    /// <summary>
    /// Identify stages only: gives missing marker <paramref name="marker"/> the position of a returning
    /// anonymous marker (metres). The measurement is then gated like any other; when accepted its provenance
    /// is <see cref="SampleProvenance.Relabelled"/>. False (nothing changed) if the marker already has a measurement.
    /// </summary>
    public bool Relabel(int marker, Vec3 positionMetres)
    {
        if (Point != FrameStagePoint.Identify)
        {
            throw new InvalidOperationException("Relabel is only allowed at FrameStagePoint.Identify");
        }
        if (StatusArray[marker] != MeasurementStatus.Missing || !positionMetres.IsValid)
        {
            return false;
        }
        Raw[marker] = positionMetres;
        StatusArray[marker] = MeasurementStatus.Relabelled;
        return true;
    }

    /// <summary>
    /// Rigid-body and skeleton stages: rejects an accepted measurement as a mis-track (for example a marker
    /// further from its segment's template than its spread allows). The output falls back to the best
    /// offered estimate, the filter is not updated with it, and a <see cref="RepairEventKind.StageRejected"/>
    /// event is recorded. False when the marker had no accepted measurement, or when the detect stage has just
    /// re-accepted it as real motion after a run of rejections (its own consistent track outranks a template).
    /// </summary>
    public bool RejectMeasurement(int marker)
    {
        if (Point == FrameStagePoint.Identify)
        {
            throw new InvalidOperationException("RejectMeasurement is not allowed before detection");
        }
        var s = StatusArray[marker];
        if (s is not (MeasurementStatus.Accepted or MeasurementStatus.Relabelled or MeasurementStatus.Swapped))
        {
            return false;
        }
        if (ConfirmedMotion[marker])
        {
            // The detect stage has just re-accepted this marker after a run of consistent rejected measurements
            // (real fast motion): a stage disagreeing now has a template that is wrong for this pose, and
            // rejecting again would only restart the run on estimates that drift away from the marker.
            return false;
        }
        StatusArray[marker] = MeasurementStatus.Rejected;
        AddEvent(RepairEventKind.StageRejected, marker);
        return true;
    }

    /// <summary>
    /// The fusion point: offers an estimate of marker <paramref name="marker"/> (metres) with its per-axis
    /// standard deviation (metres) from <paramref name="source"/> (<see cref="SampleProvenance.RigidBody"/> or
    /// <see cref="SampleProvenance.Skeleton"/>). The offers of a frame are combined by inverse variance (the
    /// combination's standard deviation never below the better one's divided by sqrt 2: their errors are correlated),
    /// and the provenance is the source that carries the most weight. For a marker without an accepted measurement the
    /// session then combines that with the filter's prediction the same way, or takes whichever is the more certain
    /// (see <see cref="RepairSession"/>), within <see cref="RepairOptions.MaxSdMetres"/>. Accepted measurements are
    /// never replaced by offers. Returns true when this offer now carries the most weight.
    /// </summary>
    public bool OfferEstimate(int marker, Vec3 positionMetres, double sdMetres, SampleProvenance source)
    {
        if (source is SampleProvenance.Unavailable or SampleProvenance.Measured)
        {
            throw new ArgumentOutOfRangeException(nameof(source), source, "an offered estimate needs an estimating provenance (RigidBody, Skeleton, ...)");
        }
        if (!positionMetres.IsValid || !(sdMetres >= 0) || double.IsInfinity(sdMetres))
        {
            return false;
        }
        var slots = SlotCount[marker];
        if (slots < OfferSlots)
        {
            var at = (marker * OfferSlots) + slots;
            SlotPosition[at] = positionMetres;
            SlotSd[at] = sdMetres;
            SlotSource[at] = source;
        }
        if (slots < byte.MaxValue)
        {
            SlotCount[marker] = (byte)(slots + 1);
        }
        if (!float.IsNaN(OfferSd[marker]))
        {
            // A second opinion: the inverse-variance combination of the two.
            var previous = (double)OfferSd[marker];
            OfferPosition[marker] = Combine(OfferPosition[marker], previous, positionMetres, sdMetres, out var combinedSd);
            OfferSd[marker] = (float)combinedSd;
            if (Weight(sdMetres) <= Weight(previous))
            {
                return false;
            }
            OfferSource[marker] = source;
            OfferFromFullFit[marker] = false;
            return true;
        }
        OfferPosition[marker] = positionMetres;
        OfferSd[marker] = (float)sdMetres;
        OfferSource[marker] = source;
        OfferFromFullFit[marker] = false;
        return true;
    }

    /// <summary>
    /// The inverse-variance combination of two estimates <paramref name="a"/> and <paramref name="b"/> with per-axis
    /// standard deviations <paramref name="sdA"/> and <paramref name="sdB"/> (metres); its standard deviation, from
    /// <see cref="CombinedSd"/>, in <paramref name="sd"/>.
    /// </summary>
    internal static Vec3 Combine(Vec3 a, double sdA, Vec3 b, double sdB, out double sd)
    {
        var wa = Weight(sdA);
        var wb = Weight(sdB);
        sd = CombinedSd(wa, wb, Math.Min(sdA, sdB));
        return ((a * wa) + (b * wb)) * (1.0 / (wa + wb));
    }

    /// <summary>An estimate's inverse variance (its standard deviation floored at 1 um).</summary>
    private static double Weight(double sd) => 1.0 / Math.Max(sd * sd, 1e-12);

    /// <summary>
    /// The standard deviation of the inverse-variance combination of two estimates with weights <paramref name="w1"/>
    /// and <paramref name="w2"/> (1 / variance): 1 / sqrt(w1 + w2), but never below the better one's
    /// (<paramref name="best"/>) divided by sqrt 2. The stages' estimates share markers and models, so their errors are
    /// correlated: two of them are never counted as more than two independent estimates of equal certainty.
    /// </summary>
    internal static double CombinedSd(double w1, double w2, double best) =>
        Math.Max(Math.Sqrt(1.0 / (w1 + w2)), best * CorrelatedCombinationFloor);

    /// <summary>1 / sqrt 2: see <see cref="CombinedSd"/>.</summary>
    internal const double CorrelatedCombinationFloor = 0.7071067811865476;

    /// <summary>The session's geometry judge (the donor fill's pair statistics), or null; and which markers are in doubt
    /// this frame (failing the jump test, or in a swap).</summary>
    internal ISwapGeometry? Geometry { get; set; }

    /// <summary>Per marker: in doubt this frame (failing the jump test, or in a swap); owned by the session.</summary>
    internal bool[]? Doubtful { get; set; }

    /// <summary>Which of marker <paramref name="marker"/>'s measurement (positive) and <paramref name="alternative"/>
    /// (negative: the filter's prediction, a stage's estimate) the distances to its steadiest partners in this frame
    /// back, by <see cref="ISwapGeometry.Prefer"/>; 0 when they cannot tell, or without a geometry.</summary>
    internal int GeometryVerdict(int marker, Vec3 alternative) =>
        Geometry is null || Doubtful is null || !alternative.IsValid || !Raw[marker].IsValid
            ? 0
            : Geometry.Prefer(marker, Raw[marker], alternative, Raw, StatusArray, Doubtful);

    /// <summary>Where the markers that moved rigidly with <paramref name="marker"/> place it now, against its measurement
    /// and <paramref name="alternative"/> (chi-square distances with three degrees of freedom, by
    /// <see cref="ISwapGeometry.Place"/>); false when they cannot place it, or without a geometry.</summary>
    internal bool GeometryPlace(int marker, Vec3 alternative, out double measuredD2, out double alternativeD2)
    {
        measuredD2 = double.NaN;
        alternativeD2 = double.NaN;
        return Geometry is not null && Doubtful is not null
            && Geometry.Place(marker, Raw[marker], alternative, Raw, StatusArray, Doubtful, MeasurementSdMetres * MeasurementSdMetres, out measuredD2, out alternativeD2);
    }

    /// <summary>Marks the current best offer of <paramref name="marker"/> as a rigid fit to three or more of its
    /// segment's accepted measurements in this frame: the fusion then prefers it to the filter's extrapolation
    /// for a rejected measurement.</summary>
    internal void MarkOfferFromFullFit(int marker)
    {
        OfferFromFullFit[marker] = true;
        var slot = SlotCount[marker] - 1;
        FullFitSlot[marker] = (sbyte)(slot is >= 0 and < OfferSlots ? slot : -1);
    }

    /// <summary>Records an event for the current frame (false when the frame's event buffer is full).</summary>
    public bool AddEvent(RepairEventKind kind, int marker, int otherMarker = -1, int frames = 0) =>
        EventBuffer.Add(new RepairEvent(kind, marker, FrameNumber, otherMarker, frames));

    internal void ClearOffers()
    {
        Array.Fill(OfferSd, float.NaN);
        Array.Clear(SlotCount);
        Array.Fill(FullFitSlot, (sbyte)-1);
    }
}
