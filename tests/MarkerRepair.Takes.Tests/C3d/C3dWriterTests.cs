using System.Buffers.Binary;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>The writer on takes built in memory: provenance conventions, large label and frame
/// counts, units, storage and axes.</summary>
public sealed class C3dWriterTests
{
    private static Take Synthetic(int markers, int frames, int firstFrame = 0, int seed = 1)
    {
        var names = Enumerable.Range(1, markers).Select(i => "Subject:M" + i).ToArray();
        var take = new Take(240, firstFrame, names, frames) { SourceUnit = LengthUnit.Millimetres };
        var random = new Random(seed);
        for (var f = 0; f < frames; f++)
        {
            for (var m = 0; m < markers; m++)
            {
                if (random.Next(10) == 0)
                {
                    continue; // gap
                }
                take.Set(f, m, new Vec3(random.NextDouble() * 4 - 2, random.NextDouble() * 2 + 0.01, random.NextDouble() * 3 - 1.5));
            }
        }
        return take;
    }

    [Fact]
    public void Write_EstimatedSamples_ReadBackPresentWithResidualZeroAndNoCameras()
    {
        var take = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        var provenance = take.EnsureProvenance();
        var estimated = new List<int>();
        for (var i = 0; i < take.Positions.Length; i += 37)
        {
            if (take.Positions[i].IsValid)
            {
                provenance[i] = i % 2 == 0 ? SampleProvenance.Predicted : SampleProvenance.RigidBody;
                estimated.Add(i);
            }
        }
        var gap = Array.FindIndex(take.Positions, p => !p.IsValid);
        take.Positions[gap] = new Vec3(0.1, 0.2, 0.3);
        provenance[gap] = SampleProvenance.Skeleton;
        estimated.Add(gap);

        var back = C3dRoundTripTests.RoundTrip(take);
        var doc = (C3dDocument)back.SourceDocument!;
        var original = (C3dDocument)take.SourceDocument!;

        foreach (var i in estimated)
        {
            Assert.True(back.Positions[i].IsValid);
            Assert.Equal(0f, back.Residuals![i]);
            Assert.Equal(0, doc.CameraMask(i / take.MarkerCount, i % take.MarkerCount));
        }
        // Measured samples keep residual and camera mask.
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (provenance[i] == SampleProvenance.Measured)
            {
                Assert.Equal(take.Residuals![i], back.Residuals![i]);
                Assert.Equal(original.CameraMask(i / take.MarkerCount, i % take.MarkerCount), doc.CameraMask(i / take.MarkerCount, i % take.MarkerCount));
            }
        }
    }

    [Fact]
    public void Write_MissingSample_IsZeroCoordinatesAndFloatMinusOne()
    {
        var take = new Take(100, 0, ["A"], 2);
        take.Set(0, 0, new Vec3(1, 2, 3));
        using var stream = new MemoryStream();
        C3dFile.Write(take, stream);
        var bytes = stream.ToArray();
        var dataStart = (BinaryPrimitives.ReadUInt16LittleEndian(bytes.AsSpan(16)) - 1) * 512;
        var missing = bytes.AsSpan(dataStart + 16, 16);
        Assert.Equal(0f, BinaryPrimitives.ReadSingleLittleEndian(missing));
        Assert.Equal(0f, BinaryPrimitives.ReadSingleLittleEndian(missing[4..]));
        Assert.Equal(0f, BinaryPrimitives.ReadSingleLittleEndian(missing[8..]));
        Assert.Equal(-1f, BinaryPrimitives.ReadSingleLittleEndian(missing[12..]));
        Assert.Equal(2 + bytes[512 + 2], dataStart / 512 + 1);
        // Header: Intel, float storage (negative scale), 1-based frames.
        Assert.Equal(0x50, bytes[1]);
        Assert.Equal(84, bytes[512 + 3]);
        Assert.True(BinaryPrimitives.ReadSingleLittleEndian(bytes.AsSpan(12)) < 0);
        Assert.Equal(1, BinaryPrimitives.ReadUInt16LittleEndian(bytes.AsSpan(6)));
        Assert.Equal(2, BinaryPrimitives.ReadUInt16LittleEndian(bytes.AsSpan(8)));
    }

    [Fact]
    public void Write_MeasuredWithoutResidual_GetsSmallPositiveResidual()
    {
        var take = new Take(100, 0, ["A"], 1);
        take.Set(0, 0, new Vec3(1, 2, 3));
        var back = C3dRoundTripTests.RoundTrip(take);
        Assert.True(back.Residuals![0] > 0);
        Assert.True(back.Residuals[0] <= 0.001f);
    }

    [Fact]
    public void WriteRead_NewTake_FloatExactWithGaps()
    {
        var take = Synthetic(5, 300);
        var back = C3dRoundTripTests.RoundTrip(take);
        C3dAssert.EqualAtFloat32(take, back, LengthUnit.Millimetres);
        Assert.Equal(LengthUnit.Millimetres, back.SourceUnit);
        Assert.Equal(GapStats.Of(take), GapStats.Of(back));
    }

    [Fact]
    public void WriteRead_NewTake_IntegerStorageWithinHalfStep()
    {
        var take = Synthetic(5, 300);
        var back = C3dRoundTripTests.RoundTrip(take, new C3dWriteOptions { IntegerStorage = true, Units = LengthUnit.Metres });
        var doc = (C3dDocument)back.SourceDocument!;
        Assert.False(doc.IsFloat);
        Assert.Equal(LengthUnit.Metres, back.SourceUnit);
        // Largest coordinate 2 m over 32000 steps: about 0.06 mm per step.
        Assert.InRange(doc.Scale, 1e-5f, 1e-4f);
        C3dAssert.EqualWithin(take, back, doc.Scale / 2 * 1.000001);
    }

    [Fact]
    public void WriteRead_MoreThan255Markers_UsesLabels2()
    {
        var take = Synthetic(300, 3);
        var back = C3dRoundTripTests.RoundTrip(take);
        var doc = (C3dDocument)back.SourceDocument!;
        Assert.Equal(255, doc.Parameters.Find("POINT", "LABELS")!.GetStrings().Length);
        Assert.Equal(45, doc.Parameters.Find("POINT", "LABELS2")!.GetStrings().Length);
        Assert.Equal(take.MarkerNames, back.MarkerNames);
        C3dAssert.EqualAtFloat32(take, back, LengthUnit.Millimetres);
    }

    [Fact]
    public void WriteRead_MoreThan65535Frames_UsesTrialFields()
    {
        var take = new Take(1000, 0, ["A"], 70_000);
        for (var f = 0; f < take.FrameCount; f++)
        {
            take.Set(f, 0, new Vec3(0.001 * (f % 1000) + 0.5, 1, 2));
        }
        var back = C3dRoundTripTests.RoundTrip(take);
        Assert.Equal(70_000, back.FrameCount);
        Assert.Equal(0, back.FirstFrame);
        C3dAssert.EqualAtFloat32(take, back, LengthUnit.Metres);
        var doc = (C3dDocument)back.SourceDocument!;
        Assert.NotNull(doc.Parameters.Find("TRIAL", "ACTUAL_END_FIELD"));
    }

    [Fact]
    public void WriteRead_FirstFrameBeyond16Bits_IsKept()
    {
        var take = Synthetic(2, 10, firstFrame: 100_000);
        var back = C3dRoundTripTests.RoundTrip(take);
        Assert.Equal(100_000, back.FirstFrame);
        Assert.Equal(10, back.FrameCount);
    }

    [Theory]
    [InlineData(UpAxis.Z)]
    [InlineData(UpAxis.Y)]
    [InlineData(UpAxis.Unknown)]
    public void WriteRead_UpAxis_IsStatedByScreenParameters(UpAxis up)
    {
        var take = Synthetic(2, 4);
        take.UpAxis = up;
        Assert.Equal(up, C3dRoundTripTests.RoundTrip(take).UpAxis);
    }

    [Fact]
    public void Write_TrimmedTakeFromC3d_KeepsAnalogAndMasksByFrameNumber()
    {
        var take = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        var original = (C3dDocument)take.SourceDocument!;
        var trimmed = new Take(take.FrameRateHz, take.FirstFrame + 100, take.MarkerNames.Reverse().ToArray(), 50)
        {
            SourceUnit = take.SourceUnit,
            SourceDocument = take.SourceDocument,
        };
        for (var f = 0; f < 50; f++)
        {
            for (var m = 0; m < take.MarkerCount; m++)
            {
                trimmed.Set(f, take.MarkerCount - 1 - m, take.Get(f + 100, m));
            }
        }
        var back = C3dRoundTripTests.RoundTrip(trimmed);
        var doc = (C3dDocument)back.SourceDocument!;
        Assert.Equal(100, back.FirstFrame);
        for (var f = 0; f < 50; f++)
        {
            Assert.True(original.AnalogFrame(f + 100).SequenceEqual(doc.AnalogFrame(f)));
            for (var m = 0; m < take.MarkerCount; m++)
            {
                if (trimmed.IsPresent(f, take.MarkerCount - 1 - m))
                {
                    Assert.Equal(original.CameraMask(f + 100, m), doc.CameraMask(f, take.MarkerCount - 1 - m));
                }
            }
        }
    }

    [Fact]
    public void Write_EmptyTake_ReadsBack()
    {
        var take = new Take(60, 0, [], 0);
        var back = C3dRoundTripTests.RoundTrip(take);
        Assert.Equal(0, back.FrameCount);
        Assert.Equal(0, back.MarkerCount);
        Assert.Equal(60, back.FrameRateHz);
    }
}
