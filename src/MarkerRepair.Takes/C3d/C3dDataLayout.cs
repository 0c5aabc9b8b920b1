namespace MarkerRepair.Takes.C3d;

/// <summary>
/// How the data section of one file is laid out: per frame, <see cref="PointCount"/> points of four
/// words (X, Y, Z, residual/camera word) then <see cref="AnalogValuesPerFrame"/> analog words; words
/// are 4-byte floats when <see cref="IsFloat"/>, else 16-bit integers.
/// </summary>
/// <param name="PointCount">Points per frame.</param>
/// <param name="AnalogValuesPerFrame">Analog words per frame (channels x samples per frame).</param>
/// <param name="IsFloat">Float storage (POINT:SCALE negative).</param>
/// <param name="ScaleAbs">|POINT:SCALE|: file units per integer step, and per residual step.</param>
/// <param name="AnalogUnsigned">Integer analog words are unsigned (ANALOG:FORMAT = UNSIGNED).</param>
internal readonly record struct C3dDataLayout(int PointCount, int AnalogValuesPerFrame, bool IsFloat, float ScaleAbs, bool AnalogUnsigned)
{
    /// <summary>Bytes per word.</summary>
    public int WordSize => IsFloat ? 4 : 2;

    /// <summary>Bytes per point (four words).</summary>
    public int PointSize => 4 * WordSize;

    /// <summary>Bytes per frame.</summary>
    public long FrameSize => ((long)PointCount * 4 + AnalogValuesPerFrame) * WordSize;
}
