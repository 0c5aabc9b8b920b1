using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.Tests.MotiveCsv;
using MarkerRepair.Takes.Trc;

namespace MarkerRepair.Takes.Tests.Trc;

public sealed class TrcReadTests
{
    // OpenSim-style file, CRLF, no blank line after the coordinate row, NaN and blank cells.
    private const string Handwritten =
        "PathFileType\t4\t(X/Y/Z)\twalk.trc\r\n"
        + "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\r\n"
        + "60.00\t60.00\t3\t2\tm\t60.00\t12\t3\r\n"
        + "Frame#\tTime\tR.ASIS\t\t\tL.ASIS\t\t\r\n"
        + "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n"
        + "12\t0.183333\t0.5\t1.0\t-0.25\tNaN\tNaN\tNaN\r\n"
        + "13\t0.2\t0.51\t1.01\t-0.24\t\t\t\r\n"
        + "14\t0.216667\t0.52\t1.02\t-0.23\t0.1\t0.9\t0.3\t\r\n";

    private static TakeFormatException Fail(string text) =>
        Assert.Throws<TakeFormatException>(() => TrcFile.Read(TestTakes.Utf8(text), "bad.trc"));

    [Fact]
    public void Read_Handwritten_NamesRateUnitsFirstFrameAndGaps()
    {
        var take = TrcFile.Read(TestTakes.Utf8(Handwritten), "walk.trc");

        Assert.Equal(["R.ASIS", "L.ASIS"], take.MarkerNames);
        Assert.Equal(60.0, take.FrameRateHz);
        Assert.Equal(LengthUnit.Metres, take.SourceUnit);
        Assert.Equal(12, take.FirstFrame);
        Assert.Equal(3, take.FrameCount);
        Assert.Equal(new Vec3(0.5, 1.0, -0.25), take.Get(0, 0));
        Assert.False(take.IsPresent(0, 1)); // NaN
        Assert.False(take.IsPresent(1, 1)); // blank
        Assert.Equal(new Vec3(0.1, 0.9, 0.3), take.Get(2, 1));
        Assert.Equal(UpAxis.Y, take.UpAxis);
        Assert.Equal("walk.trc", take.Metadata.Single(p => p.Key == "FileName").Value);
        Assert.Equal("12", take.Metadata.Single(p => p.Key == "OrigDataStartFrame").Value);
    }

    [Fact]
    public void Read_Millimetres_ConvertsToMetres()
    {
        var take = TrcFile.Read(TestTakes.Utf8(Handwritten.Replace("\tm\t", "\tmm\t", StringComparison.Ordinal)), "mm.trc");

        Assert.Equal(LengthUnit.Millimetres, take.SourceUnit);
        Assert.Equal(0.0005, take.Get(0, 0).X, 15);
    }

    [Fact]
    public void Read_NonNumericCell_NamesLineColumnAndMarker()
    {
        var ex = Fail(Handwritten.Replace("0.51\t1.01", "0.51\tabc", StringComparison.Ordinal));

        Assert.Equal("line 7, column 4 (marker 'R.ASIS' Y)", ex.Location);
        Assert.StartsWith("bad.trc: line 7", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_ShortRow_NamesLine()
    {
        var ex = Fail(Handwritten.Replace("-0.24\t\t\t\r\n", "-0.24\r\n", StringComparison.Ordinal));

        Assert.Equal("line 7", ex.Location);
        Assert.Contains("5 columns but the header has 8", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_TruncatedFile_NamesLine()
    {
        var ex = Fail(Handwritten[..^12]);

        Assert.Equal("line 8", ex.Location);
    }

    [Fact]
    public void Read_FewerRowsThanNumFrames_SaysTruncated()
    {
        var ex = Fail(Handwritten.Replace("60.00\t60.00\t3\t", "60.00\t60.00\t4\t", StringComparison.Ordinal));

        Assert.Equal("line 9", ex.Location);
        Assert.Contains("NumFrames 4", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_MissingCoordinateRow_NamesLine5()
    {
        var ex = Fail(Handwritten.Replace("\t\tX1\tY1\tZ1\tX2\tY2\tZ2\r\n", "", StringComparison.Ordinal));

        Assert.Equal("line 5", ex.Location);
        Assert.Contains("X1 Y1 Z1", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_NumMarkersDisagreesWithNames_Fails()
    {
        var ex = Fail(Handwritten.Replace("\t3\t2\tm\t", "\t3\t3\tm\t", StringComparison.Ordinal));

        Assert.Equal("line 3", ex.Location);
        Assert.Contains("NumMarkers is 3", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_NotATrc_Fails()
    {
        var ex = Fail("Format Version,1.23\n");

        Assert.Equal("line 1", ex.Location);
        Assert.Contains("PathFileType", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_UnknownUnits_Fails()
    {
        var ex = Fail(Handwritten.Replace("\tm\t", "\tinches\t", StringComparison.Ordinal));

        Assert.Contains("inches", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_HeaderOnly_EndsInHeader_Fails()
    {
        var ex = Fail(Handwritten[..Handwritten.IndexOf("Frame#", StringComparison.Ordinal)]);

        Assert.Equal("line 4", ex.Location);
    }
}
