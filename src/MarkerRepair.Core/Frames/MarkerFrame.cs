using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Frames;

/// <summary>
/// One frame of labelled (and anonymous) markers flowing through the repair pipeline. The same type
/// carries a live NatNet frame and a frame replayed from a take. It is allocated once per marker
/// layout and reused for every frame: fill it, pass it to <c>RepairSession.Process</c>, which repairs
/// it in place, read it, fill it again.
/// <para>
/// Per labelled marker (slot <c>i</c>, in the layout's order) the frame holds a position in
/// <b>metres</b> (axes as the source gives them: Motive and NatNet are Y-up, right-handed), whether it
/// was measured this frame, a residual in metres, and after repair a <see cref="SampleProvenance"/>
/// and the standard deviation of the estimate in metres.
/// </para>
/// <para>
/// Input contract: a slot is a measurement when <see cref="Measured"/> is true and its position is
/// finite; anything else (flag false, occluded, NaN) is missing. Output contract (after
/// <c>Process</c>): <see cref="Positions"/> holds the repaired value (the measurement itself, bit for bit,
/// when it was judged good), <see cref="Provenance"/> says where it came from, <see cref="SdMetres"/>
/// gives its standard deviation, and an <see cref="SampleProvenance.Unavailable"/> slot holds
/// <see cref="Vec3.Missing"/> and a NaN standard deviation. <see cref="Measured"/> and
/// <see cref="ResidualMetres"/> keep what the source sent.
/// </para>
/// Not thread-safe: one thread fills, processes and reads a frame at a time.
/// </summary>
public sealed class MarkerFrame
{
    /// <summary>Default room for anonymous (unlabelled) markers.</summary>
    public const int DefaultAnonymousCapacity = 256;

    private readonly Vec3[] _positions;
    private readonly bool[] _measured;
    private readonly float[] _residualMetres;
    private readonly SampleProvenance[] _provenance;
    private readonly float[] _sdMetres;
    private readonly Vec3[] _anonymousPositions;
    private readonly int[] _anonymousIds;

    /// <summary>Creates a frame for <paramref name="markerCount"/> labelled markers, every slot missing.</summary>
    /// <param name="markerCount">Number of labelled marker slots (the layout's marker count).</param>
    /// <param name="anonymousCapacity">How many anonymous markers one frame can carry; more are dropped
    /// by <see cref="TryAddAnonymous"/>.</param>
    public MarkerFrame(int markerCount, int anonymousCapacity = DefaultAnonymousCapacity)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(markerCount);
        ArgumentOutOfRangeException.ThrowIfNegative(anonymousCapacity);
        MarkerCount = markerCount;
        _positions = new Vec3[markerCount];
        _measured = new bool[markerCount];
        _residualMetres = new float[markerCount];
        _provenance = new SampleProvenance[markerCount];
        _sdMetres = new float[markerCount];
        _anonymousPositions = new Vec3[anonymousCapacity];
        _anonymousIds = new int[anonymousCapacity];
        Clear();
    }

    /// <summary>Number of labelled marker slots.</summary>
    public int MarkerCount { get; }

    /// <summary>The source's frame number (Motive frame counter, or the take's first frame plus the index).
    /// Consecutive frames differ by one; a larger step is a dropped frame.</summary>
    public long FrameNumber { get; set; }

    /// <summary>Capture timestamp in seconds (NatNet timestamp, or frame index / rate in replay).</summary>
    public double TimestampSeconds { get; set; }

    /// <summary>Position per labelled marker in metres; <see cref="Vec3.Missing"/> where absent.</summary>
    public Span<Vec3> Positions => _positions;

    /// <summary>Per labelled marker: true when the source measured it this frame (not occluded).</summary>
    public Span<bool> Measured => _measured;

    /// <summary>Per labelled marker: the source's residual in metres (NatNet residual, C3D residual), NaN when unknown.</summary>
    public Span<float> ResidualMetres => _residualMetres;

    /// <summary>Per labelled marker: where the value came from (set by the repair).</summary>
    public Span<SampleProvenance> Provenance => _provenance;

    /// <summary>Per labelled marker: standard deviation of the value in metres (per axis), NaN when unavailable
    /// (set by the repair; a measurement judged good gets the measurement noise).</summary>
    public Span<float> SdMetres => _sdMetres;

    /// <summary>How many anonymous markers <see cref="AnonymousPositions"/> can hold.</summary>
    public int AnonymousCapacity => _anonymousPositions.Length;

    /// <summary>Number of anonymous (unlabelled) markers in this frame.</summary>
    public int AnonymousCount { get; private set; }

    /// <summary>Anonymous marker positions in metres, the first <see cref="AnonymousCount"/> valid.</summary>
    public ReadOnlySpan<Vec3> AnonymousPositions => _anonymousPositions.AsSpan(0, AnonymousCount);

    /// <summary>Anonymous marker ids from the source (NatNet marker id, CSV <c>Unlabeled NNNN</c>), same order.</summary>
    public ReadOnlySpan<int> AnonymousIds => _anonymousIds.AsSpan(0, AnonymousCount);

    /// <summary>Stores a measured position (metres) for labelled marker <paramref name="marker"/>.</summary>
    public void SetMeasured(int marker, Vec3 positionMetres, float residualMetres = float.NaN)
    {
        _positions[marker] = positionMetres;
        _measured[marker] = true;
        _residualMetres[marker] = residualMetres;
        _provenance[marker] = SampleProvenance.Measured;
        _sdMetres[marker] = float.NaN;
    }

    /// <summary>Marks labelled marker <paramref name="marker"/> missing this frame.</summary>
    public void SetMissing(int marker)
    {
        _positions[marker] = Vec3.Missing;
        _measured[marker] = false;
        _residualMetres[marker] = float.NaN;
        _provenance[marker] = SampleProvenance.Unavailable;
        _sdMetres[marker] = float.NaN;
    }

    /// <summary>Adds an anonymous marker; false (and nothing stored) when the frame is full.</summary>
    public bool TryAddAnonymous(Vec3 positionMetres, int id = -1)
    {
        if (AnonymousCount >= _anonymousPositions.Length)
        {
            return false;
        }
        _anonymousPositions[AnonymousCount] = positionMetres;
        _anonymousIds[AnonymousCount] = id;
        AnonymousCount++;
        return true;
    }

    /// <summary>Removes the anonymous marker at <paramref name="index"/> (for example once a stage gave it a label);
    /// the last one takes its place, so order is not kept.</summary>
    public void RemoveAnonymousAt(int index)
    {
        if ((uint)index >= (uint)AnonymousCount)
        {
            throw new ArgumentOutOfRangeException(nameof(index), index, $"anonymous index outside 0..{AnonymousCount - 1}");
        }
        AnonymousCount--;
        _anonymousPositions[index] = _anonymousPositions[AnonymousCount];
        _anonymousIds[index] = _anonymousIds[AnonymousCount];
    }

    /// <summary>Removes every anonymous marker.</summary>
    public void ClearAnonymous() => AnonymousCount = 0;

    /// <summary>Every labelled slot missing, no anonymous markers; frame number and timestamp zero.</summary>
    public void Clear()
    {
        Array.Fill(_positions, Vec3.Missing);
        Array.Clear(_measured);
        Array.Fill(_residualMetres, float.NaN);
        Array.Clear(_provenance);
        Array.Fill(_sdMetres, float.NaN);
        AnonymousCount = 0;
        FrameNumber = 0;
        TimestampSeconds = 0;
    }

    /// <summary>Copies everything from a frame of the same marker count (anonymous markers up to this frame's capacity).</summary>
    public void CopyFrom(MarkerFrame source)
    {
        ArgumentNullException.ThrowIfNull(source);
        if (source.MarkerCount != MarkerCount)
        {
            throw new ArgumentException($"source has {source.MarkerCount} markers, this frame {MarkerCount}", nameof(source));
        }
        FrameNumber = source.FrameNumber;
        TimestampSeconds = source.TimestampSeconds;
        source._positions.CopyTo(_positions, 0);
        source._measured.CopyTo(_measured, 0);
        source._residualMetres.CopyTo(_residualMetres, 0);
        source._provenance.CopyTo(_provenance, 0);
        source._sdMetres.CopyTo(_sdMetres, 0);
        var n = Math.Min(source.AnonymousCount, _anonymousPositions.Length);
        Array.Copy(source._anonymousPositions, _anonymousPositions, n);
        Array.Copy(source._anonymousIds, _anonymousIds, n);
        AnonymousCount = n;
    }
}
