using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.C3d;

/// <summary>Writes a take as Intel C3D: header (block 1), parameters (from block 2), data.</summary>
internal static class C3dWriter
{
    private const int ParameterBlock = 2;

    public static void Write(Take take, Stream stream, C3dWriteOptions options)
    {
        var name = stream is FileStream fs ? fs.Name : "C3D output";
        if (take.MarkerCount > short.MaxValue)
        {
            throw new TakeFormatException(name, "parameter POINT:USED", FormattableString.Invariant(
                $"{take.MarkerCount} markers; a C3D file holds at most {short.MaxValue} points"));
        }
        var doc = take.SourceDocument as C3dDocument;
        var unit = options.Units ?? take.SourceUnit;
        var metresPerUnit = LengthUnits.MetresPer(unit);
        var isFloat = !options.IntegerStorage;
        var scaleAbs = C3dScaleChoice.Choose(take, doc, unit, isFloat, name);
        var scale = isFloat ? -scaleAbs : scaleAbs;
        var analogValues = doc?.AnalogValuesPerFrame ?? 0;
        var layout = new C3dDataLayout(take.MarkerCount, analogValues, isFloat, scaleAbs, doc?.AnalogUnsigned ?? false);
        if (layout.FrameSize > int.MaxValue)
        {
            throw new TakeFormatException(name, "parameter POINT:USED", "a frame of this take is too large for C3D");
        }
        var map = new C3dPointMap(take, doc);

        byte[] section;
        int blocks;
        try
        {
            var plan = C3dParameterPlan.Build(take, doc, map, unit, scale);
            C3dParameterSection.WriteIntel(plan.Groups, plan.Parameters, out blocks);
            plan.SetDataStart(ParameterBlock + blocks);
            section = C3dParameterSection.WriteIntel(plan.Groups, plan.Parameters, out blocks);
        }
        catch (InvalidOperationException e)
        {
            throw new TakeFormatException(name, "parameter section", e.Message, e);
        }
        catch (ArgumentOutOfRangeException e)
        {
            throw new TakeFormatException(name, "parameter section", e.Message, e);
        }

        var header = new C3dHeader
        {
            ParameterBlock = ParameterBlock,
            PointCount = take.MarkerCount,
            AnalogValuesPerFrame = analogValues,
            FirstFrameField = (int)Math.Clamp((long)take.FirstFrame + 1, 1, ushort.MaxValue),
            LastFrameField = (int)Math.Clamp((long)take.FirstFrame + take.FrameCount, 0, ushort.MaxValue),
            MaxInterpolationGap = doc?.MaxInterpolationGap ?? 0,
            Scale = scale,
            DataStartBlock = ParameterBlock + blocks,
            AnalogSamplesPerFrame = doc?.AnalogSamplesPerFrame ?? 1,
            FrameRate = (float)take.FrameRateHz,
            Events = doc?.Events ?? [],
        };
        var headerBlock = new byte[C3dHeader.Size];
        header.WriteIntel(headerBlock);
        stream.Write(headerBlock);
        stream.Write(section);
        C3dDataWriter.Write(stream, take, doc, map, layout, metresPerUnit);
    }
}
