using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Takes;

/// <summary>
/// A recorded take in memory, whatever file it came from: frame rate, first frame number, marker
/// names in order and, per frame and marker, a position in <b>metres</b> (double precision) with an
/// explicit missing state (<see cref="Vec3.Missing"/>), an optional residual, and after a repair the
/// provenance of each sample. Axes are those of the source (<see cref="UpAxis"/>); nothing here
/// converts them. Not thread-safe for writing.
/// </summary>
public sealed class Take
{
    private readonly string[] _markerNames;

    /// <summary>Creates a take with every sample missing.</summary>
    /// <param name="frameRateHz">Frames per second; must be positive and finite.</param>
    /// <param name="firstFrame">The frame number of the first frame (C3D header, Motive "Frame" column).</param>
    /// <param name="markerNames">Marker labels in column order.</param>
    /// <param name="frameCount">Number of frames.</param>
    public Take(double frameRateHz, int firstFrame, IReadOnlyList<string> markerNames, int frameCount)
        : this(frameRateHz, firstFrame, markerNames, frameCount, fillMissing: true)
    {
    }

    /// <summary>As the public constructor; without <paramref name="fillMissing"/> the positions are left uninitialised
    /// for a caller that writes every one of them (a copy).</summary>
    private Take(double frameRateHz, int firstFrame, IReadOnlyList<string> markerNames, int frameCount, bool fillMissing)
    {
        ArgumentNullException.ThrowIfNull(markerNames);
        if (!(frameRateHz > 0) || !double.IsFinite(frameRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), frameRateHz, "frame rate must be positive");
        }
        ArgumentOutOfRangeException.ThrowIfNegative(frameCount);
        FrameRateHz = frameRateHz;
        FirstFrame = firstFrame;
        FrameCount = frameCount;
        _markerNames = [.. markerNames];
        MarkerIds = new string[_markerNames.Length];
        Array.Fill(MarkerIds, string.Empty);
        var count = checked(frameCount * _markerNames.Length);
        if (fillMissing)
        {
            Positions = new Vec3[count];
            Array.Fill(Positions, Vec3.Missing);
        }
        else
        {
            Positions = GC.AllocateUninitializedArray<Vec3>(count);
        }
    }

    /// <summary>Frames per second.</summary>
    public double FrameRateHz { get; }

    /// <summary>Frame number of frame index 0.</summary>
    public int FirstFrame { get; }

    /// <summary>Number of frames.</summary>
    public int FrameCount { get; }

    /// <summary>Marker labels in order.</summary>
    public IReadOnlyList<string> MarkerNames => _markerNames;

    /// <summary>Per-marker id text from the source (Motive CSV ID row); empty where none.</summary>
    public string[] MarkerIds { get; }

    /// <summary>Number of markers.</summary>
    public int MarkerCount => _markerNames.Length;

    /// <summary>Duration in seconds (<see cref="FrameCount"/> / <see cref="FrameRateHz"/>).</summary>
    public double DurationSeconds => FrameCount / FrameRateHz;

    /// <summary>Positions in metres, indexed <c>frame * MarkerCount + marker</c>; missing is NaN.</summary>
    public Vec3[] Positions { get; }

    /// <summary>Per-sample residual in metres (C3D residual, NatNet residual), same indexing as
    /// <see cref="Positions"/>; NaN where unknown. Null when the source has none.</summary>
    public float[]? Residuals { get; private set; }

    /// <summary>Per-sample provenance after a repair, same indexing; null for a take as read.</summary>
    public SampleProvenance[]? Provenance { get; private set; }

    /// <summary>The length unit the source file used (positions here are always metres).</summary>
    public LengthUnit SourceUnit { get; set; } = LengthUnit.Metres;

    /// <summary>The up axis stated or implied by the source.</summary>
    public UpAxis UpAxis { get; set; } = UpAxis.Unknown;

    /// <summary>The format the take was read from ("c3d", "motive-csv", "trc"), or null.</summary>
    public string? SourceFormat { get; set; }

    /// <summary>Header fields of the source kept verbatim, in order (Motive CSV first row, TRC header).</summary>
    public List<KeyValuePair<string, string>> Metadata { get; } = [];

    /// <summary>Rigid bodies and bones read from the source, kept for writing back.</summary>
    public List<RigidBodyTrack> RigidBodies { get; } = [];

    /// <summary>Format-specific content not modelled here (C3D parameters, analog data), kept so
    /// the writer of the same format can preserve it. Opaque to everything else.</summary>
    public object? SourceDocument { get; set; }

    /// <summary>Frame number of frame index <paramref name="frame"/>.</summary>
    public int FrameNumber(int frame) => FirstFrame + frame;

    /// <summary>Index of a marker by exact label, or -1.</summary>
    public int IndexOf(string markerName) => Array.IndexOf(_markerNames, markerName);

    /// <summary>The position of a marker in a frame, metres.</summary>
    public Vec3 Get(int frame, int marker) => Positions[Index(frame, marker)];

    /// <summary>Sets the position of a marker in a frame, metres.</summary>
    public void Set(int frame, int marker, Vec3 positionMetres) => Positions[Index(frame, marker)] = positionMetres;

    /// <summary>True when the sample has a value.</summary>
    public bool IsPresent(int frame, int marker) => Positions[Index(frame, marker)].IsValid;

    /// <summary>The positions of one frame, one per marker.</summary>
    public Span<Vec3> Frame(int frame) => Positions.AsSpan(frame * MarkerCount, MarkerCount);

    /// <summary>Creates <see cref="Residuals"/> (all NaN) if absent, and returns it.</summary>
    public float[] EnsureResiduals()
    {
        if (Residuals is null)
        {
            Residuals = new float[Positions.Length];
            Array.Fill(Residuals, float.NaN);
        }
        return Residuals;
    }

    /// <summary>Creates <see cref="Provenance"/> if absent (measured where present, unavailable elsewhere), and returns it.</summary>
    public SampleProvenance[] EnsureProvenance()
    {
        if (Provenance is null)
        {
            Provenance = new SampleProvenance[Positions.Length];
            for (var i = 0; i < Positions.Length; i++)
            {
                Provenance[i] = Positions[i].IsValid ? SampleProvenance.Measured : SampleProvenance.Unavailable;
            }
        }
        return Provenance;
    }

    /// <summary>A deep copy (positions, residuals, provenance, metadata, rigid bodies share nothing mutable
    /// except <see cref="SourceDocument"/>, which writers only read).</summary>
    public Take Clone()
    {
        var copy = new Take(FrameRateHz, FirstFrame, _markerNames, FrameCount, fillMissing: false)
        {
            SourceUnit = SourceUnit,
            UpAxis = UpAxis,
            SourceFormat = SourceFormat,
            SourceDocument = SourceDocument,
        };
        Array.Copy(MarkerIds, copy.MarkerIds, MarkerIds.Length);
        Array.Copy(Positions, copy.Positions, Positions.Length);
        if (Residuals is not null)
        {
            Array.Copy(Residuals, copy.EnsureResiduals(), Residuals.Length);
        }
        if (Provenance is not null)
        {
            Array.Copy(Provenance, copy.EnsureProvenance(), Provenance.Length);
        }
        copy.Metadata.AddRange(Metadata);
        foreach (var rb in RigidBodies)
        {
            var c = new RigidBodyTrack(rb.Name, rb.Id, rb.Kind, FrameCount) { Parent = rb.Parent, HasMeanError = rb.HasMeanError };
            rb.Positions.CopyTo(c.Positions, FrameCount);
            rb.Rotations.CopyTo(c.Rotations, FrameCount);
            rb.MeanErrorMetres.CopyTo(c.MeanErrorMetres, FrameCount);
            foreach (var m in rb.Markers)
            {
                var cm = new AttachedMarkerTrack(m.Name, m.Id, FrameCount) { HasQuality = m.HasQuality };
                Array.Copy(m.Positions, cm.Positions, FrameCount);
                Array.Copy(m.Quality, cm.Quality, FrameCount);
                c.Markers.Add(cm);
            }
            copy.RigidBodies.Add(c);
        }
        return copy;
    }

    private int Index(int frame, int marker)
    {
        if ((uint)frame >= (uint)FrameCount)
        {
            throw new ArgumentOutOfRangeException(nameof(frame), frame, $"frame index outside 0..{FrameCount - 1}");
        }
        if ((uint)marker >= (uint)MarkerCount)
        {
            throw new ArgumentOutOfRangeException(nameof(marker), marker, $"marker index outside 0..{MarkerCount - 1}");
        }
        return frame * MarkerCount + marker;
    }
}
