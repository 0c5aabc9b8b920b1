using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Reads a whole C3D file held in memory into a <see cref="Take"/> (positions in metres) with a
/// <see cref="C3dDocument"/> for rewriting. Every size the file states is checked against the file
/// length before anything is allocated from it.
/// </summary>
internal static class C3dReader
{
    private const int Block = C3dHeader.Size;

    public static Take Read(byte[] bytes, string name)
    {
        var source = new C3dSource(bytes, name);
        var head = source.Slice(0, C3dHeader.Size, "the 512-byte header");
        if (head[1] != C3dHeader.Key)
        {
            throw source.At(1, FormattableString.Invariant(
                $"not a C3D file: the second header byte must be 0x50, found 0x{head[1]:X2}"));
        }
        var parameterBlock = head[0];
        if (parameterBlock == 0)
        {
            throw source.At(0, "the header's parameter block number is 0 (blocks are numbered from 1)");
        }
        var parameterOffset = (parameterBlock - 1L) * Block;
        var preamble = source.Slice(parameterOffset, 4, "the parameter section preamble");
        var processor = preamble[3] switch
        {
            (byte)C3dProcessorType.Intel => C3dProcessorType.Intel,
            (byte)C3dProcessorType.Dec => C3dProcessorType.Dec,
            (byte)C3dProcessorType.Mips => C3dProcessorType.Mips,
            _ => throw source.At(parameterOffset + 3, FormattableString.Invariant(
                $"unknown processor type {preamble[3]} (84 Intel, 85 DEC, 86 MIPS)")),
        };
        var format = new C3dNumberFormat(processor);
        var header = C3dHeader.Read(head, format);

        var blocks = preamble[2];
        if (blocks == 0)
        {
            throw source.At(parameterOffset + 2, "the parameter section declares 0 blocks");
        }
        var declaredEnd = parameterOffset + blocks * (long)Block;
        if (declaredEnd > source.Length)
        {
            throw source.At(parameterOffset + 2, FormattableString.Invariant(
                $"the parameter section declares {blocks} blocks, to byte {declaredEnd}, past the end of the file at byte {source.Length}"));
        }
        var limit = declaredEnd;
        if (header.DataStartBlock > parameterBlock)
        {
            limit = Math.Min(limit, (header.DataStartBlock - 1L) * Block);
        }
        var parameters = C3dParameterSection.Read(source, parameterOffset, limit, format);

        var scale = ReadScale(source, header, parameters);
        var rate = ReadRate(source, header, parameters);
        var unit = ReadUnit(parameters);
        var points = header.PointCount;
        var analogFormat = parameters.Find("ANALOG", "FORMAT");
        var layout = new C3dDataLayout(
            points,
            header.AnalogValuesPerFrame,
            scale < 0,
            Math.Abs(scale),
            analogFormat is not null && analogFormat.GetText().Trim().Equals("UNSIGNED", StringComparison.OrdinalIgnoreCase));

        var dataOffset = ReadDataOffset(source, header, parameters, parameterBlock);
        var range = C3dFrameRange.Resolve(header, parameters);
        var frames = CheckFrames(source, range, layout, dataOffset);
        if (range.FirstFrame > int.MaxValue)
        {
            throw source.AtParameter("TRIAL", "ACTUAL_START_FIELD", FormattableString.Invariant(
                $"first frame {range.FirstFrame} is beyond the supported range"));
        }

        var labels = ReadLabels(source, parameters, "LABELS", points, true);
        var descriptions = ReadLabels(source, parameters, "DESCRIPTIONS", 0, false);
        var take = new Take(rate, (int)range.FirstFrame, labels, frames)
        {
            SourceUnit = unit,
            SourceFormat = "c3d",
            UpAxis = C3dScreenAxes.UpAxisOf(parameters.Find("POINT", "Y_SCREEN")),
        };
        var residuals = take.EnsureResiduals();
        var masks = new byte[(long)frames * points];
        var analog = new float[(long)frames * layout.AnalogValuesPerFrame];
        if (frames > 0)
        {
            var data = source.Slice(dataOffset, frames * layout.FrameSize, "the data section");
            C3dDataReader.Read(data, layout, format, frames, LengthUnits.MetresPer(unit), take.Positions, residuals, masks, analog);
        }
        take.SourceDocument = new C3dDocument(parameters, masks, analog)
        {
            Processor = processor,
            Scale = scale,
            Unit = unit,
            FirstFrame = take.FirstFrame,
            FrameCount = frames,
            PointLabels = labels,
            PointDescriptions = descriptions,
            AnalogValuesPerFrame = layout.AnalogValuesPerFrame,
            AnalogSamplesPerFrame = header.AnalogSamplesPerFrame,
            AnalogUnsigned = layout.AnalogUnsigned,
            MaxInterpolationGap = header.MaxInterpolationGap,
            Events = header.Events,
        };
        return take;
    }

    private static float ReadScale(C3dSource source, C3dHeader header, C3dParameterSection parameters)
    {
        var p = parameters.Find("POINT", "SCALE");
        if (p is null)
        {
            if (header.Scale == 0 || !float.IsFinite(header.Scale))
            {
                throw source.At(C3dHeader.ScaleOffset, FormattableString.Invariant(
                    $"the header's point scale is {header.Scale} and there is no POINT:SCALE; it must be a non-zero number"));
            }
            return header.Scale;
        }
        if (p.Type == C3dParameterType.Char || p.ElementCount < 1)
        {
            throw source.AtParameter("POINT", "SCALE", "must hold a number");
        }
        var scale = (float)p.GetNumber(0);
        if (scale == 0 || !float.IsFinite(scale))
        {
            throw source.AtParameter("POINT", "SCALE", FormattableString.Invariant(
                $"is {scale}; it must be a non-zero number (negative = float storage)"));
        }
        return scale;
    }

    private static double ReadRate(C3dSource source, C3dHeader header, C3dParameterSection parameters)
    {
        var p = parameters.Find("POINT", "RATE");
        if (p is not null && p.Type != C3dParameterType.Char)
        {
            var rate = p.GetNumber(0);
            if (rate > 0 && double.IsFinite(rate))
            {
                return rate;
            }
        }
        if (header.FrameRate > 0 && float.IsFinite(header.FrameRate))
        {
            return header.FrameRate;
        }
        throw source.AtParameter("POINT", "RATE", FormattableString.Invariant(
            $"no positive frame rate: POINT:RATE is {(p is null ? "absent" : p.GetNumber(0).ToString(System.Globalization.CultureInfo.InvariantCulture))} and the header says {header.FrameRate}"));
    }

    private static LengthUnit ReadUnit(C3dParameterSection parameters)
    {
        var p = parameters.Find("POINT", "UNITS");
        // C3D's customary unit is the millimetre; a missing or unrecognised POINT:UNITS means mm.
        return p is not null && LengthUnits.TryParse(p.GetText(), out var unit) ? unit : LengthUnit.Millimetres;
    }

    private static long ReadDataOffset(C3dSource source, C3dHeader header, C3dParameterSection parameters, int parameterBlock)
    {
        long block = header.DataStartBlock;
        if (block <= parameterBlock)
        {
            var p = parameters.Find("POINT", "DATA_START");
            block = p?.GetCount(0) ?? 0;
            if (block <= parameterBlock)
            {
                throw source.At(C3dHeader.DataStartOffset, FormattableString.Invariant(
                    $"the data start block is {header.DataStartBlock} (POINT:DATA_START {(p is null ? "absent" : block.ToString(System.Globalization.CultureInfo.InvariantCulture))}); it must come after the parameter block {parameterBlock}"));
            }
        }
        return (block - 1) * Block;
    }

    private static int CheckFrames(C3dSource source, C3dFrameRange range, C3dDataLayout layout, long dataOffset)
    {
        var frames = range.FrameCount;
        if (frames > int.MaxValue)
        {
            throw source.AtParameter("POINT", "FRAMES", FormattableString.Invariant($"{frames} frames is beyond the supported range"));
        }
        var frameSize = layout.FrameSize;
        if (frames == 0 || frameSize == 0)
        {
            return (int)frames;
        }
        var available = Math.Max(0, source.Length - dataOffset);
        var complete = available / frameSize;
        if (complete < frames)
        {
            throw source.At(dataOffset + complete * frameSize, FormattableString.Invariant(
                $"the data section from byte {dataOffset} holds {complete} complete frames but the file declares {frames} (header/POINT:FRAMES) of {layout.PointCount} points and {layout.AnalogValuesPerFrame} analog values, {frameSize} bytes each"));
        }
        return (int)frames;
    }

    /// <summary>LABELS, then LABELS2, LABELS3... concatenated; padded with generated names to
    /// <paramref name="count"/> (when <paramref name="pad"/>) and cut to it when count is positive.</summary>
    private static string[] ReadLabels(C3dSource source, C3dParameterSection parameters, string baseName, int count, bool pad)
    {
        var all = new List<string>();
        for (var n = 1; ; n++)
        {
            var name = n == 1 ? baseName : baseName + n.ToString(System.Globalization.CultureInfo.InvariantCulture);
            var p = parameters.Find("POINT", name);
            if (p is null)
            {
                break;
            }
            if (p.Type != C3dParameterType.Char)
            {
                if (!pad)
                {
                    break; // descriptions are informative only: a malformed one is dropped
                }
                throw source.AtParameter("POINT", name, "must hold characters");
            }
            all.AddRange(p.GetStrings());
            if (count > 0 && all.Count >= count)
            {
                break;
            }
        }
        if (count > 0 && all.Count > count)
        {
            all.RemoveRange(count, all.Count - count);
        }
        while (pad && all.Count < count)
        {
            all.Add(FormattableString.Invariant($"Point{all.Count + 1}"));
        }
        return [.. all];
    }
}
