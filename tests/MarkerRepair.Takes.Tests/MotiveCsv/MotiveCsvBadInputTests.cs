using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.MotiveCsv;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

public sealed class MotiveCsvBadInputTests
{
    private const string Header = "Format Version,1.23,Export Frame Rate,100.000000,Total Exported Frames,3,Length Units,Millimeters\n\n"
        + ",Type,Marker,Marker,Marker,Marker,Marker,Marker\n,Name,A,A,A,B,B,B\n,ID,1,1,1,2,2,2\n,,Position,Position,Position,Position,Position,Position\n"
        + "Frame,Time (Seconds),X,Y,Z,X,Y,Z\n";

    private static TakeFormatException Fail(string csv, string name = "bad.csv") =>
        Assert.Throws<TakeFormatException>(() => MotiveCsvFile.Read(TestTakes.Utf8(csv), name));

    [Fact]
    public void Good_Baseline_Reads()
    {
        var take = MotiveCsvFile.Read(TestTakes.Utf8(Header + "0,0,1,2,3,4,5,6\n1,0.01,1,2,3,,,\n2,0.02,1,2,3,4,5,6,,,,\n"), "good.csv");

        Assert.Equal(3, take.FrameCount);
        Assert.False(take.IsPresent(1, 1));
    }

    [Fact]
    public void Read_NonNumericCell_NamesFileLineAndColumn()
    {
        var ex = Fail(Header + "0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4,abc,6\n2,0.02,1,2,3,4,5,6\n");

        Assert.Equal("line 9, column 7 (Marker 'B' Position Y)", ex.Location);
        Assert.StartsWith("bad.csv: line 9, column 7", ex.Message, StringComparison.Ordinal);
        Assert.Contains("'abc' is not a number", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_NonNumericFrame_NamesLine()
    {
        var ex = Fail(Header + "0,0,1,2,3,4,5,6\nframe1,0.01,1,2,3,4,5,6\n");

        Assert.Contains("line 9, column 1 (Frame)", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_ShortRow_NamesLine()
    {
        var ex = Fail(Header + "0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4\n2,0.02,1,2,3,4,5,6\n");

        Assert.Equal("line 9", ex.Location);
        Assert.Contains("has 6 columns but the header has 8", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_ExtraValueBeyondHeader_NamesLineAndColumn()
    {
        var ex = Fail(Header + "0,0,1,2,3,4,5,6,,7\n");

        Assert.Equal("line 8, column 10", ex.Location);
    }

    [Fact]
    public void Read_MissingAxisRow_NamesTheFirstDataLine()
    {
        var csv = Header.Replace("Frame,Time (Seconds),X,Y,Z,X,Y,Z\n", "", StringComparison.Ordinal) + "0,0,1,2,3,4,5,6\n";

        var ex = Fail(csv);

        Assert.Equal("line 7", ex.Location);
        Assert.Contains("axis row", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_FileEndingInTheHeader_SaysTruncated()
    {
        var ex = Fail(Header[..Header.IndexOf(",,Position", StringComparison.Ordinal)]);

        Assert.Equal("line 6", ex.Location);
        Assert.Contains("end of file before the axis row", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_TruncatedInsideARow_NamesTheLastLine()
    {
        var csv = Header + "0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4,5,6\n2,0.02,1,2,3,4,";

        var ex = Fail(csv);

        Assert.Equal("line 10", ex.Location);
    }

    [Fact]
    public void Read_FewerRowsThanTotalExportedFrames_SaysTruncated()
    {
        var ex = Fail(Header + "0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4,5,6\n");

        Assert.Equal("line 10", ex.Location);
        Assert.Contains("truncated", ex.Message, StringComparison.Ordinal);
        Assert.Contains("Total Exported Frames 3", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_RealFileCutInHalf_FailsWithLineNumber()
    {
        var bytes = File.ReadAllBytes(SharedData.File("takes/motive-csv/test_markers_enabled.csv"));

        var ex = Assert.Throws<TakeFormatException>(() => MotiveCsvFile.Read(new MemoryStream(bytes, 0, bytes.Length / 2), "half.csv"));

        Assert.Matches(@"^half\.csv: line \d+", ex.Message);
    }

    [Fact]
    public void Read_NoFrameRate_NamesFirstLine()
    {
        var ex = Fail(Header.Replace("Export Frame Rate,100.000000,", "", StringComparison.Ordinal) + "0,0,1,2,3,4,5,6\n");

        Assert.Equal("line 1", ex.Location);
        Assert.Contains("Export Frame Rate", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_UnknownUnit_NamesFirstLine()
    {
        var ex = Fail(Header.Replace("Millimeters", "Furlongs", StringComparison.Ordinal));

        Assert.Equal("line 1", ex.Location);
        Assert.Contains("Furlongs", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_MarkerWithTwoColumns_NamesComponentRow()
    {
        const string csv = "Format Version,1.23,Export Frame Rate,100\n\n,Type,Marker,Marker\n,Name,A,A\n,,Position,Position\nFrame,Time (Seconds),X,Y\n";

        var ex = Fail(csv);

        Assert.Equal("line 5, column 3", ex.Location);
        Assert.Contains("Position X, Y and Z", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_RigidBodyMarkerWithoutBody_Fails()
    {
        const string csv = "Format Version,1.23,Export Frame Rate,100\n\n,Type,Rigid Body Marker,Rigid Body Marker,Rigid Body Marker\n,Name,X:1,X:1,X:1\n"
            + ",,Position,Position,Position\nFrame,Time (Seconds),X,Y,Z\n";

        var ex = Fail(csv);

        Assert.Contains("belongs to no rigid body", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_NotACsvAtAll_Fails()
    {
        var ex = Fail("\u0089PNG\r\n\u001a\n binary junk");

        Assert.Contains("end of file before the axis row", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_EmptyFile_Fails()
    {
        var ex = Fail(string.Empty);

        Assert.Equal("line 1", ex.Location);
    }
}
