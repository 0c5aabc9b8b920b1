using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Everything a C3D file held beyond the take model, so that <see cref="C3dFile.Write"/> can write
/// the file again: every parameter group and parameter (raw, Intel-encoded), the header events, the
/// analog samples of every frame and the camera mask of every point sample. Stored in
/// <see cref="Take.SourceDocument"/>; never modified after reading.
/// </summary>
internal sealed class C3dDocument
{
    private readonly byte[] _cameraMasks;
    private readonly float[] _analog;

    public C3dDocument(C3dParameterSection parameters, byte[] cameraMasks, float[] analog)
    {
        Parameters = parameters;
        _cameraMasks = cameraMasks;
        _analog = analog;
    }

    /// <summary>Every group and parameter of the file, in file order.</summary>
    public C3dParameterSection Parameters { get; }

    /// <summary>The processor type the file was written with.</summary>
    public required C3dProcessorType Processor { get; init; }

    /// <summary>POINT:SCALE as the file used it (negative = float storage).</summary>
    public required float Scale { get; init; }

    /// <summary>The file's length unit (POINT:UNITS).</summary>
    public required LengthUnit Unit { get; init; }

    /// <summary>Frame number of the first frame (0-based numbering, as <see cref="Take.FirstFrame"/>).</summary>
    public required int FirstFrame { get; init; }

    /// <summary>Frames in the file.</summary>
    public required int FrameCount { get; init; }

    /// <summary>The point labels in file order, one per point.</summary>
    public required IReadOnlyList<string> PointLabels { get; init; }

    /// <summary>POINT:DESCRIPTIONS in file order (may be shorter than the labels).</summary>
    public required IReadOnlyList<string> PointDescriptions { get; init; }

    /// <summary>Analog words per frame (channels x samples per frame).</summary>
    public required int AnalogValuesPerFrame { get; init; }

    /// <summary>Analog samples per point frame (header word 10).</summary>
    public required int AnalogSamplesPerFrame { get; init; }

    /// <summary>Integer analog words were unsigned (ANALOG:FORMAT UNSIGNED).</summary>
    public required bool AnalogUnsigned { get; init; }

    /// <summary>Header word 6, the maximum interpolation gap.</summary>
    public required int MaxInterpolationGap { get; init; }

    /// <summary>The header events.</summary>
    public required IReadOnlyList<C3dEvent> Events { get; init; }

    /// <summary>Float storage (POINT:SCALE negative).</summary>
    public bool IsFloat => Scale < 0;

    /// <summary>Number of points per frame.</summary>
    public int PointCount => PointLabels.Count;

    /// <summary>Analog channels (words per frame / samples per frame).</summary>
    public int AnalogChannelCount => AnalogSamplesPerFrame > 0 ? AnalogValuesPerFrame / AnalogSamplesPerFrame : 0;

    /// <summary>The camera mask (bits 0..6) of point <paramref name="point"/> in frame index <paramref name="frame"/>.</summary>
    public byte CameraMask(int frame, int point) => _cameraMasks[frame * PointCount + point];

    /// <summary>The raw analog words of frame index <paramref name="frame"/> (integer words as their value,
    /// unscaled: ANALOG:SCALE, OFFSET and GEN_SCALE are not applied).</summary>
    public ReadOnlySpan<float> AnalogFrame(int frame) => _analog.AsSpan(frame * AnalogValuesPerFrame, AnalogValuesPerFrame);
}
