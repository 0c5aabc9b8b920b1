using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.MotiveCsv;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

public sealed class MotiveCsvRealFileTests
{
    private static string MarkersEnabled => SharedData.File("takes/motive-csv/test_markers_enabled.csv");

    private static string Default => SharedData.File("takes/motive-csv/test_default.csv");

    [Fact]
    public void Read_MarkersEnabled_HasEighteenUnlabeledMarkersAt360HzInMillimetres()
    {
        var take = MotiveCsvFile.Read(MarkersEnabled);

        Assert.Equal("motive-csv", take.SourceFormat);
        Assert.Equal(18, take.MarkerCount);
        Assert.Equal("Unlabeled 1036", take.MarkerNames[0]);
        Assert.Equal("Unlabeled 1053", take.MarkerNames[17]);
        Assert.Equal("1A2A8F984BAAD11EE", take.MarkerIds[0]);
        Assert.Equal("12A2A8F984BAAD11EE", take.MarkerIds[17]);
        Assert.Equal(1353, take.FrameCount);
        Assert.Equal(360.0, take.FrameRateHz);
        Assert.Equal(0, take.FirstFrame);
        Assert.Equal(LengthUnit.Millimetres, take.SourceUnit);
        Assert.Equal(UpAxis.Y, take.UpAxis);
        Assert.Empty(take.RigidBodies);
    }

    [Fact]
    public void Read_MarkersEnabled_ConvertsMillimetresToMetres()
    {
        var take = MotiveCsvFile.Read(MarkersEnabled);

        // Row "0,0.000000,2659.741943,-830.793884,-2862.191650,2030.914551,..."
        var first = take.Get(0, 0);
        Assert.Equal(2.659741943, first.X, 12);
        Assert.Equal(-0.830793884, first.Y, 12);
        Assert.Equal(-2.862191650, first.Z, 12);
        Assert.Equal(2.030914551, take.Get(0, 1).X, 12);
        // Last row "1352,3.756000,2659.801025,-830.914673,-2862.259033,..."
        var last = take.Get(1352, 0);
        Assert.Equal(2.659801025, last.X, 12);
        Assert.Equal(-2.862259033, last.Z, 12);
    }

    [Fact]
    public void Read_MarkersEnabled_EmptyCellsAreMissing_ThreeMarkersWithGaps()
    {
        var take = MotiveCsvFile.Read(MarkersEnabled);

        var missing = 0;
        var markersWithGaps = 0;
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var gaps = 0;
            for (var f = 0; f < take.FrameCount; f++)
            {
                if (!take.IsPresent(f, m))
                {
                    gaps++;
                }
            }
            missing += gaps;
            markersWithGaps += gaps > 0 ? 1 : 0;
        }
        // Columns of Unlabeled 1051/1052 are empty in frames 0..347 / 0..348, 1053 in all but one frame.
        Assert.Equal(348 + 349 + 1352, missing);
        Assert.Equal(0.0841, missing / (double)(take.FrameCount * take.MarkerCount), 4);
        Assert.Equal(3, markersWithGaps);
        Assert.False(take.IsPresent(347, 15));
        Assert.True(take.IsPresent(348, 15));
        Assert.False(take.IsPresent(348, 16));
        Assert.True(take.IsPresent(349, 16));
    }

    [Fact]
    public void Read_MarkersEnabled_KeepsFirstRowPairsInOrder_StartTimeAsText()
    {
        var take = MotiveCsvFile.Read(MarkersEnabled);

        string[] keys =
        [
            "Format Version", "Take Name", "Take Notes", "Capture Frame Rate", "Export Frame Rate", "Capture Start Time",
            "Capture Start Frame", "Total Frames in Take", "Total Exported Frames", "Rotation Type", "Length Units", "Coordinate Space",
        ];
        Assert.Equal(keys, take.Metadata.Select(p => p.Key).ToArray());
        Assert.Equal("1.23", take.Metadata[0].Value);
        Assert.Equal("test", take.Metadata[1].Value);
        Assert.Equal(string.Empty, take.Metadata[2].Value);
        Assert.Equal("2023-11-28 10.27.58.765 DU.", take.Metadata[5].Value);
        Assert.Equal("78593", take.Metadata[6].Value);
        Assert.Equal("Global", take.Metadata[11].Value);
    }

    [Fact]
    public void Read_Default_HasNoMarkersButEveryFrameRow()
    {
        // The file has the header and 1353 rows of "frame,time" only (no marker columns).
        var take = MotiveCsvFile.Read(Default);

        Assert.Equal(0, take.MarkerCount);
        Assert.Equal(1353, take.FrameCount);
        Assert.Equal(0, take.FirstFrame);
        Assert.Equal(360.0, take.FrameRateHz);
        Assert.Equal(LengthUnit.Millimetres, take.SourceUnit);
        Assert.Empty(take.RigidBodies);
        Assert.Equal(12, take.Metadata.Count);
    }

    [Fact]
    public void Write_MarkersEnabled_ReproducesEveryValueCellOfTheOriginal()
    {
        var take = MotiveCsvFile.Read(MarkersEnabled);
        var written = TestTakes.Text(s => MotiveCsvFile.Write(take, s));

        var original = File.ReadAllLines(MarkersEnabled);
        var lines = written.Split('\n');
        Assert.Equal(original.Length + 1, lines.Length); // the written text ends with a line break
        Assert.Equal(string.Empty, lines[^1]);
        for (var i = 2; i < original.Length; i++)
        {
            var expectedCells = original[i].Split(',');
            var actualCells = lines[i].Split(',');
            Assert.Equal(expectedCells.Length, actualCells.Length);
            // Header rows equal cell for cell; data rows equal from the first value on (Motive rounds
            // its time column to milliseconds, MarkerRepair writes frame / rate).
            var from = i >= 7 ? 2 : 0;
            Assert.Equal(expectedCells[from..], actualCells[from..]);
            if (i >= 7)
            {
                Assert.Equal(expectedCells[0], actualCells[0]);
                Assert.Equal(double.Parse(expectedCells[1], System.Globalization.CultureInfo.InvariantCulture),
                    double.Parse(actualCells[1], System.Globalization.CultureInfo.InvariantCulture), 3);
            }
        }
        Assert.Equal(original[0], lines[0]);
        Assert.Equal(string.Empty, lines[1]);
    }

    [Fact]
    public void Write_Default_ThenRead_KeepsFramesAndMetadata()
    {
        var take = MotiveCsvFile.Read(Default);
        using var ms = new MemoryStream();
        MotiveCsvFile.Write(take, ms);
        ms.Position = 0;

        var back = MotiveCsvFile.Read(ms, "default.csv");

        Assert.Equal(0, back.MarkerCount);
        Assert.Equal(1353, back.FrameCount);
        Assert.Equal(take.Metadata, back.Metadata);
    }
}
