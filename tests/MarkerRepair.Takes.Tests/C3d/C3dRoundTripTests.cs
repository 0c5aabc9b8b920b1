using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Write-then-read of every real C3D: equal to the storage precision, gaps included,
/// parameters, analog data, events and camera masks preserved.</summary>
public sealed class C3dRoundTripTests
{
    public static TheoryData<string> FileNames => C3dRealFileTests.FileNames;

    internal static Take RoundTrip(Take take, C3dWriteOptions? options = null)
    {
        using var stream = new MemoryStream();
        C3dFile.Write(take, stream, options);
        Assert.Equal(0, stream.Length % 512);
        stream.Position = 0;
        return C3dFile.Read(stream, "round trip");
    }

    [Theory]
    [MemberData(nameof(FileNames))]
    public void WriteRead_FloatStorage_EqualsOriginalAtFloat32WithGaps(string file)
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf(file));
        var back = RoundTrip(original);

        Assert.Equal(original.SourceUnit, back.SourceUnit);
        Assert.Equal(original.UpAxis, back.UpAxis);
        C3dAssert.EqualAtFloat32(original, back, original.SourceUnit);
        Assert.Equal(original.Residuals, back.Residuals);
        Assert.True(((C3dDocument)back.SourceDocument!).IsFloat);
        Assert.Equal(GapStats.Of(original), GapStats.Of(back));
    }

    [Theory]
    [MemberData(nameof(FileNames))]
    public void WriteRead_IntegerStorage_EqualsOriginalWithinHalfAScaleStep(string file)
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf(file));
        var back = RoundTrip(original, new C3dWriteOptions { IntegerStorage = true });

        var doc = (C3dDocument)back.SourceDocument!;
        Assert.False(doc.IsFloat);
        var halfStepMetres = doc.Scale / 2 * LengthUnits.MetresPer(doc.Unit);
        C3dAssert.EqualWithin(original, back, halfStepMetres * 1.000001);
        if (file == "walkingOptiTrack.c3d")
        {
            // The source's own integer scale still covers the data: the rewrite is exact.
            Assert.Equal(0.14490029215812683f, doc.Scale);
            Assert.Equal(original.Positions, back.Positions);
        }
    }

    [Fact]
    public void WriteRead_Eb015pr_AnalogParametersEventsAndCameraMasksSurvive()
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        var back = RoundTrip(original);
        var a = (C3dDocument)original.SourceDocument!;
        var b = (C3dDocument)back.SourceDocument!;

        Assert.Equal(a.AnalogValuesPerFrame, b.AnalogValuesPerFrame);
        Assert.Equal(a.AnalogSamplesPerFrame, b.AnalogSamplesPerFrame);
        for (var f = 0; f < a.FrameCount; f++)
        {
            Assert.True(a.AnalogFrame(f).SequenceEqual(b.AnalogFrame(f)), $"analog frame {f} differs");
            for (var p = 0; p < a.PointCount; p++)
            {
                Assert.Equal(a.CameraMask(f, p), b.CameraMask(f, p));
            }
        }
        Assert.Equal(ParameterNames(a), ParameterNames(b));
        Assert.Equal(a.Events, b.Events);
        Assert.Equal(a.MaxInterpolationGap, b.MaxInterpolationGap);
        foreach (var p in a.Parameters.Parameters)
        {
            var group = a.Parameters.GroupName(p.GroupId);
            if (group == "POINT")
            {
                continue;
            }
            var q = b.Parameters.Find(group, p.Name)!;
            Assert.Equal(p.Type, q.Type);
            Assert.True(p.Dimensions.SequenceEqual(q.Dimensions), $"{group}:{p.Name} dimensions");
            Assert.True(p.Data.SequenceEqual(q.Data), $"{group}:{p.Name} data");
            Assert.Equal(p.Description, q.Description);
        }
        Assert.Equal(a.Scale, b.Scale);
        Assert.Equal(a.PointDescriptions.Take(20), b.PointDescriptions.Take(20));
    }

    [Fact]
    public void WriteRead_DecIntegerFile_BecomesIntelKeepingEveryParameter()
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf("walkingOptiTrack.c3d"));
        var back = RoundTrip(original);
        var a = (C3dDocument)original.SourceDocument!;
        var b = (C3dDocument)back.SourceDocument!;
        Assert.Equal(C3dProcessorType.Dec, a.Processor);
        Assert.Equal(C3dProcessorType.Intel, b.Processor);
        Assert.Equal(ParameterNames(a), ParameterNames(b));
        Assert.Equal("+X", b.Parameters.Find("POINT", "X_SCREEN")!.GetText());
        Assert.Equal(160f, (float)b.Parameters.Find("POINT", "RATE")!.GetNumber(0));
    }

    [Fact]
    public void WriteRead_UnitsOptionMetres_ConvertsMillimetreFile()
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        var back = RoundTrip(original, new C3dWriteOptions { Units = LengthUnit.Metres });

        Assert.Equal(LengthUnit.Metres, back.SourceUnit);
        Assert.Equal("m", ((C3dDocument)back.SourceDocument!).Parameters.Find("POINT", "UNITS")!.GetText());
        // Float32 in metres: about 2.4e-7 m resolution near 2 m.
        C3dAssert.EqualWithin(original, back, 3e-7);
        // The residual resolution follows the unit: the same residuals come back.
        for (var i = 0; i < original.Positions.Length; i++)
        {
            Assert.Equal(original.Residuals![i], back.Residuals![i], 1e-9f);
        }
    }

    [Fact]
    public void WriteRead_TennisServeInMillimetres_ScalesPositions()
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf("kinematics_tennis_serve_nan.c3d"));
        var back = RoundTrip(original, new C3dWriteOptions { Units = LengthUnit.Millimetres });

        Assert.Equal(LengthUnit.Millimetres, back.SourceUnit);
        C3dAssert.EqualWithin(original, back, 1e-6);
        Assert.Equal(GapStats.Of(original), GapStats.Of(back));
    }

    [Fact]
    public void WriteRead_Twice_IsByteIdentical()
    {
        var original = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        using var first = new MemoryStream();
        C3dFile.Write(original, first);
        first.Position = 0;
        var reread = C3dFile.Read(first, "first");
        using var second = new MemoryStream();
        C3dFile.Write(reread, second);
        Assert.Equal(first.ToArray(), second.ToArray());
    }

    private static List<string> ParameterNames(C3dDocument doc) =>
        [.. doc.Parameters.Parameters.Select(p => doc.Parameters.GroupName(p.GroupId) + ":" + p.Name).Order(StringComparer.Ordinal)];
}
