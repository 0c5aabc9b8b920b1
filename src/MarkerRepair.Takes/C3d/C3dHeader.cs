using System.Buffers.Binary;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// The 512-byte C3D header (block 1). Word numbers below are 0-based 16-bit word indices:
/// byte 0 parameter block, byte 1 key 0x50, word 1 point count, word 2 analog values per frame,
/// words 3/4 first/last frame (1-based; some writers use 0-based), word 5 max interpolation gap,
/// bytes 12..15 scale, word 8 data start block, word 9 analog samples per frame, bytes 20..23
/// frame rate, word 149 = 12345 when event labels have 4 characters, word 150 event count,
/// bytes 304.. event times, 376.. display bytes, 396.. labels.
/// </summary>
internal sealed class C3dHeader
{
    public const int Size = 512;
    public const byte Key = 0x50;
    public const int MaxEvents = 18;
    public const int ScaleOffset = 12;
    public const int DataStartOffset = 16;
    public const int FrameRateOffset = 20;

    private const int FourCharKeyWord = 149;
    private const ushort FourCharKey = 12345;
    private const int EventCountWord = 150;
    private const int EventTimesOffset = 304;
    private const int EventDisplayOffset = 376;
    private const int EventLabelsOffset = 396;

    public byte ParameterBlock { get; init; }

    public int PointCount { get; init; }

    public int AnalogValuesPerFrame { get; init; }

    public int FirstFrameField { get; init; }

    public int LastFrameField { get; init; }

    public int MaxInterpolationGap { get; init; }

    public float Scale { get; init; }

    public int DataStartBlock { get; init; }

    public int AnalogSamplesPerFrame { get; init; }

    public float FrameRate { get; init; }

    public IReadOnlyList<C3dEvent> Events { get; init; } = [];

    /// <summary>Parses a header; <paramref name="header"/> must hold <see cref="Size"/> bytes.</summary>
    public static C3dHeader Read(ReadOnlySpan<byte> header, C3dNumberFormat format)
    {
        var eventCount = Math.Min((int)Word(header, format, EventCountWord), MaxEvents);
        var events = new C3dEvent[eventCount];
        for (var i = 0; i < eventCount; i++)
        {
            events[i] = new C3dEvent(
                format.ReadSingle(header.Slice(EventTimesOffset + 4 * i, 4)),
                header[EventDisplayOffset + i],
                C3dText.Decode(header.Slice(EventLabelsOffset + 4 * i, 4)));
        }
        return new C3dHeader
        {
            ParameterBlock = header[0],
            PointCount = Word(header, format, 1),
            AnalogValuesPerFrame = Word(header, format, 2),
            FirstFrameField = Word(header, format, 3),
            LastFrameField = Word(header, format, 4),
            MaxInterpolationGap = Word(header, format, 5),
            Scale = format.ReadSingle(header.Slice(ScaleOffset, 4)),
            DataStartBlock = Word(header, format, 8),
            AnalogSamplesPerFrame = Word(header, format, 9),
            FrameRate = format.ReadSingle(header.Slice(FrameRateOffset, 4)),
            Events = events,
        };
    }

    /// <summary>Writes the header in Intel encoding into <paramref name="block"/> (at least <see cref="Size"/> bytes, zeroed).</summary>
    public void WriteIntel(Span<byte> block)
    {
        block[0] = ParameterBlock;
        block[1] = Key;
        SetWord(block, 1, PointCount);
        SetWord(block, 2, AnalogValuesPerFrame);
        SetWord(block, 3, FirstFrameField);
        SetWord(block, 4, LastFrameField);
        SetWord(block, 5, MaxInterpolationGap);
        BinaryPrimitives.WriteSingleLittleEndian(block[ScaleOffset..], Scale);
        SetWord(block, 8, DataStartBlock);
        SetWord(block, 9, AnalogSamplesPerFrame);
        BinaryPrimitives.WriteSingleLittleEndian(block[FrameRateOffset..], FrameRate);
        SetWord(block, FourCharKeyWord, FourCharKey);
        var count = Math.Min(Events.Count, MaxEvents);
        SetWord(block, EventCountWord, count);
        for (var i = 0; i < count; i++)
        {
            var e = Events[i];
            BinaryPrimitives.WriteSingleLittleEndian(block[(EventTimesOffset + 4 * i)..], e.TimeSeconds);
            block[EventDisplayOffset + i] = e.DisplayFlag;
            var label = block.Slice(EventLabelsOffset + 4 * i, 4);
            label.Fill((byte)' ');
            C3dText.Encode(e.Label, 4).CopyTo(label);
        }
    }

    private static ushort Word(ReadOnlySpan<byte> header, C3dNumberFormat format, int word) =>
        format.ReadUInt16(header.Slice(2 * word, 2));

    private static void SetWord(Span<byte> block, int word, int value) =>
        BinaryPrimitives.WriteUInt16LittleEndian(block[(2 * word)..], (ushort)Math.Clamp(value, 0, ushort.MaxValue));
}
