using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// A stage that knows which distances between markers stay constant, asked by the session about the two markers
/// of a possible swap (before it exchanges their measurements, while it keeps exchanging them, and when the filters
/// cannot tell), and about a measurement the jump test would reject. In a symmetric group an exchange keeps every distance, so the judge must be able to say that it
/// cannot tell; and its statistics soon learn from an exchange that went unnoticed, so it decides within frames.
/// </summary>
internal interface ISwapGeometry
{
    /// <summary>
    /// Which labelling of markers <paramref name="i"/> and <paramref name="j"/> their partners' distances in this frame
    /// back: negative when the source's labels agree with them and the exchanged ones clearly do not, positive for the
    /// reverse. When the distances give no verdict (a mirror-symmetric pair, or too few steady partners), the side the
    /// two markers sit on among two partners rigid with both decides. Zero when the geometry cannot tell (a flat symmetric group, too few partners, both or
    /// neither fit).
    /// <paramref name="raw"/> holds the source's measurements (metres) and <paramref name="status"/> which of them are measured;
    /// partners marked <paramref name="doubtful"/> (in a swap, or failing the jump test, this frame) are no evidence.
    /// </summary>
    int Judge(int i, int j, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status, ReadOnlySpan<bool> doubtful);

    /// <summary>
    /// Which of two positions of marker <paramref name="i"/> (metres), its measurement <paramref name="measured"/> or the
    /// filter's <paramref name="predicted"/> one, its partners' distances in this frame back, by the rule of
    /// <see cref="Judge"/>: negative for the prediction, positive for the measurement (which must also fit them itself,
    /// within two spreads a partner on average), zero when the geometry cannot tell.
    /// The jump test asks it before it rejects a measurement (a sudden acceleration that the constant-velocity
    /// prediction missed keeps the marker where its partners place it, and the prediction is what is wrong), before it
    /// ends a run at a spike's end, whether a measurement that left a run's own track ends the run, whether a run goes
    /// on inside the gate, and the rigid-body stage before it rejects a mis-track (with its template's position).
    /// </summary>
    int Prefer(int i, Vec3 measured, Vec3 predicted, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status, ReadOnlySpan<bool> doubtful);

    /// <summary>
    /// Where the markers that moved rigidly with marker <paramref name="i"/> place it now: a weighted rigid fit of its
    /// best-ranked partners measured in this frame (not <paramref name="doubtful"/>), from the last frame the marker was
    /// trusted to this one, applied to its position then. Returns false when there is no such fit (fewer than three
    /// partners, or the marker was last trusted too long ago); otherwise the squared distances of
    /// <paramref name="measured"/> and of <paramref name="alternative"/> from that placement, each divided by the
    /// per-axis variance of their difference (the fill's calibrated variance at that age plus the measurement's), so that
    /// each is chi-square with three degrees of freedom when it is right. Unlike <see cref="Prefer"/>, which sees only
    /// distances, this sees a displacement in any direction.
    /// </summary>
    bool Place(int i, Vec3 measured, Vec3 alternative, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status,
        ReadOnlySpan<bool> doubtful, double measurementVariance, out double measuredD2, out double alternativeD2);

    /// <summary>The mean distance between markers <paramref name="i"/> and <paramref name="j"/> over the recent frames both
    /// were measured, metres; NaN when not known yet.</summary>
    double MeanDistance(int i, int j);
}
