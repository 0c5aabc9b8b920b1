using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.MotiveCsv;
using MarkerRepair.Takes.Tests.MotiveCsv;
using MarkerRepair.Takes.Trc;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.Trc;

public sealed class TrcRoundTripTests
{
    private static double Tolerance(LengthUnit unit) => 0.5e-6 * LengthUnits.MetresPer(unit) * 1.0001;

    [Theory]
    [InlineData(LengthUnit.Millimetres, 21)]
    [InlineData(LengthUnit.Metres, 22)]
    [InlineData(LengthUnit.Centimetres, 23)]
    public void WriteRead_WithGaps_EqualToSixDecimals_AndNoNaNText(LengthUnit unit, int seed)
    {
        var take = TestTakes.Random(300, 8, seed, gapFraction: 0.2, unit: unit);
        // Whole-frame and whole-marker gaps too.
        for (var m = 0; m < take.MarkerCount; m++)
        {
            take.Set(5, m, Vec3.Missing);
        }
        for (var f = 0; f < take.FrameCount; f++)
        {
            take.Set(f, 3, Vec3.Missing);
        }

        var text = TestTakes.Text(s => TrcFile.Write(take, s));
        var back = TrcFile.Read(TestTakes.Utf8(text), "rt.trc");

        Assert.DoesNotContain("nan", text, StringComparison.OrdinalIgnoreCase);
        Assert.Equal("trc", back.SourceFormat);
        Assert.Equal(unit, back.SourceUnit);
        Assert.Equal(UpAxis.Y, back.UpAxis);
        Assert.Equal(take.FrameRateHz, back.FrameRateHz);
        TestTakes.AssertSameMarkers(take, back, Tolerance(unit));
        Assert.Equal(text, TestTakes.Text(s => TrcFile.Write(back, s)));
    }

    [Fact]
    public void Write_Header_IsTheStandardFiveLinesAndABlankLine()
    {
        var take = new Take(100, 1, ["LASI", "RASI"], 2) { SourceUnit = LengthUnit.Millimetres };
        take.Set(0, 0, new Vec3(0.001, 0.002, -0.003));
        take.Set(1, 1, new Vec3(1, 2, 3));

        var lines = TestTakes.Text(s => TrcFile.Write(take, s)).Split('\n');

        Assert.Equal("PathFileType\t4\t(X/Y/Z)\t", lines[0]);
        Assert.Equal("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames", lines[1]);
        Assert.Equal("100\t100\t2\t2\tmm\t100\t1\t2", lines[2]);
        Assert.Equal("Frame#\tTime\tLASI\t\t\tRASI\t\t", lines[3]);
        Assert.Equal("\t\tX1\tY1\tZ1\tX2\tY2\tZ2", lines[4]);
        Assert.Equal(string.Empty, lines[5]);
        Assert.Equal("1\t0.000000\t1.000000\t2.000000\t-3.000000\t\t\t", lines[6]);
        Assert.Equal("2\t0.010000\t\t\t\t1000.000000\t2000.000000\t3000.000000", lines[7]);
        Assert.Equal(string.Empty, lines[8]);
        Assert.Equal(9, lines.Length);
    }

    [Fact]
    public void Write_UnitsOption_Metres()
    {
        var take = new Take(50, 0, ["A"], 1) { SourceUnit = LengthUnit.Millimetres };
        take.Set(0, 0, new Vec3(0.5, 1.25, -2));

        var text = TestTakes.Text(s => TrcFile.Write(take, s, new TrcWriteOptions { Units = LengthUnit.Metres }));

        Assert.Contains("\tm\t", text, StringComparison.Ordinal);
        Assert.Contains("0\t0.000000\t0.500000000\t1.250000000\t-2.000000000\n", text, StringComparison.Ordinal);
    }

    [Fact]
    public void Write_MarkerNameWithTab_Throws()
    {
        var take = new Take(50, 0, ["A\tB"], 1);

        Assert.Throws<ArgumentException>(() => TrcFile.Write(take, new MemoryStream()));
    }

    [Fact]
    public void MotiveCsv_ToTrc_AndBack_KeepsEveryValue()
    {
        var csv = MotiveCsvFile.Read(SharedData.File("takes/motive-csv/test_markers_enabled.csv"));

        var trcText = TestTakes.Text(s => TrcFile.Write(csv, s));
        var trc = TrcFile.Read(TestTakes.Utf8(trcText), "converted.trc");
        var csvAgain = TestTakes.Text(s => MotiveCsvFile.Write(trc, s));
        var original = TestTakes.Text(s => MotiveCsvFile.Write(csv, s));

        Assert.DoesNotContain("nan", trcText, StringComparison.OrdinalIgnoreCase);
        Assert.Equal(LengthUnit.Millimetres, trc.SourceUnit);
        Assert.Equal(csv.FrameRateHz, trc.FrameRateHz);
        TestTakes.AssertSameMarkers(csv, trc, Tolerance(LengthUnit.Millimetres));
        // Same data rows (the first rows differ: TRC carries no Motive metadata or IDs).
        var a = original.Split('\n');
        var b = csvAgain.Split('\n');
        Assert.Equal(a.Length, b.Length);
        for (var i = 7; i < a.Length; i++)
        {
            Assert.Equal(a[i], b[i]);
        }
    }

    [Fact]
    public void WriteRead_NoMarkers_RoundTrips()
    {
        var take = new Take(60, 3, [], 4);

        var back = TrcFile.Read(TestTakes.Utf8(TestTakes.Text(s => TrcFile.Write(take, s))), "empty.trc");

        Assert.Equal(0, back.MarkerCount);
        Assert.Equal(4, back.FrameCount);
        Assert.Equal(3, back.FirstFrame);
    }
}
