using System.Text.Json;
using MarkerRepair.Takes;
using MarkerRepair.Tests;

namespace MarkerRepair.Cli.Tests;

public sealed class InfoAndConvertTests
{
    private static string Tennis => SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d");

    [Fact]
    public void Info_OnTennisServe_PrintsRateFramesAndMarkers()
    {
        var (exit, output, _) = CliRunner.Run("info", Tennis);
        Assert.Equal(0, exit);
        Assert.Contains("rate:       50 Hz", output, StringComparison.Ordinal);
        Assert.Contains("frames:     1092", output, StringComparison.Ordinal);
        Assert.Contains("markers:    39", output, StringComparison.Ordinal);
        Assert.Contains("Derrick:LASI", output, StringComparison.Ordinal);
    }

    [Fact]
    public void InfoJson_OnNanTake_ReportsTheTenGapsOfOneMarker()
    {
        var (exit, output, _) = CliRunner.Run("info", SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve_nan.c3d"), "--json");
        Assert.Equal(0, exit);
        using var doc = JsonDocument.Parse(output);
        var root = doc.RootElement;
        Assert.Equal(1092, root.GetProperty("frames").GetInt32());
        Assert.Equal(50.0, root.GetProperty("frameRateHz").GetDouble(), 6);
        var withGaps = root.GetProperty("markerStats").EnumerateArray().Where(m => m.GetProperty("gaps").GetInt32() > 0).ToList();
        Assert.Single(withGaps);
        Assert.Equal(10, withGaps[0].GetProperty("gaps").GetInt32());
        Assert.Equal(42, withGaps[0].GetProperty("longestGapFrames").GetInt32());
    }

    [Fact]
    public void Info_OnTakFile_ExitsWith2AndExplainsHowToExport()
    {
        using var dir = new TempDir();
        var tak = dir.File("session.tak");
        File.WriteAllBytes(tak, [1, 2, 3, 4]);
        var (exit, _, error) = CliRunner.Run("info", tak);
        Assert.Equal(2, exit);
        Assert.Contains("closed", error, StringComparison.Ordinal);
        Assert.Contains("export", error, StringComparison.OrdinalIgnoreCase);
        Assert.Contains("CSV", error, StringComparison.Ordinal);
        Assert.Contains("C3D", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Info_OnMissingFile_ExitsWith2NamingIt()
    {
        var (exit, _, error) = CliRunner.Run("info", "/nonexistent/take.c3d");
        Assert.Equal(2, exit);
        Assert.Contains("/nonexistent/take.c3d", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Convert_C3dToCsvAndBack_KeepsEveryValue()
    {
        using var dir = new TempDir();
        var csv = dir.File("tennis.csv");
        var back = dir.File("tennis.c3d");
        Assert.Equal(0, CliRunner.Run("convert", Tennis, csv).Exit);
        Assert.Equal(0, CliRunner.Run("convert", csv, back).Exit);
        var original = TakeFiles.Read(Tennis);
        var roundTripped = TakeFiles.Read(back);
        Assert.Equal(original.MarkerNames, roundTripped.MarkerNames);
        Assert.Equal(original.FrameCount, roundTripped.FrameCount);
        Assert.Equal(original.FrameRateHz, roundTripped.FrameRateHz, 9);
        for (var i = 0; i < original.Positions.Length; i++)
        {
            var a = original.Positions[i];
            var b = roundTripped.Positions[i];
            Assert.Equal(a.IsValid, b.IsValid);
            if (a.IsValid)
            {
                // Stored as float32 in both C3D files: equal to the float.
                Assert.Equal((float)a.X, (float)b.X);
                Assert.Equal((float)a.Y, (float)b.Y);
                Assert.Equal((float)a.Z, (float)b.Z);
            }
        }
    }

    [Fact]
    public void Convert_NanGapsSurviveTrcAndCsv()
    {
        using var dir = new TempDir();
        var source = SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve_nan.c3d");
        var trc = dir.File("t.trc");
        var csv = dir.File("t.csv");
        Assert.Equal(0, CliRunner.Run("convert", source, trc).Exit);
        Assert.Equal(0, CliRunner.Run("convert", trc, csv).Exit);
        Assert.DoesNotContain("NaN", File.ReadAllText(trc), StringComparison.OrdinalIgnoreCase);
        var original = TakeFiles.Read(source);
        var result = TakeFiles.Read(csv);
        var missingOriginal = original.Positions.Count(p => !p.IsValid);
        Assert.True(missingOriginal > 0);
        Assert.Equal(missingOriginal, result.Positions.Count(p => !p.IsValid));
    }

    [Fact]
    public void Convert_OntoItsOwnInput_ExitsWith2AndLeavesTheInputUntouched()
    {
        using var dir = new TempDir();
        var copy = dir.File("take.c3d");
        File.Copy(Tennis, copy);
        var before = File.ReadAllBytes(copy);
        var (exit, _, error) = CliRunner.Run("convert", copy, copy);
        Assert.Equal(2, exit);
        Assert.Contains("overwrite", error, StringComparison.Ordinal);
        Assert.Equal(before, File.ReadAllBytes(copy));
    }

    [Fact]
    public void Convert_TruncatedInput_ExitsWith2AndWritesNoOutput()
    {
        using var dir = new TempDir();
        var truncated = dir.File("cut.c3d");
        var bytes = File.ReadAllBytes(Tennis);
        File.WriteAllBytes(truncated, bytes.AsSpan(0, bytes.Length / 3).ToArray());
        var output = dir.File("out.csv");
        var (exit, _, error) = CliRunner.Run("convert", truncated, output);
        Assert.Equal(2, exit);
        Assert.Contains("cut.c3d", error, StringComparison.Ordinal);
        Assert.False(File.Exists(output));
        Assert.Empty(Directory.GetFiles(dir.Path, "*.tmp", SearchOption.AllDirectories));
    }

    [Fact]
    public void Convert_BadCsvCell_ExitsWith2NamingTheLine()
    {
        using var dir = new TempDir();
        var csv = dir.File("bad.csv");
        var ok = dir.File("ok.csv");
        Assert.Equal(0, CliRunner.Run("convert", Tennis, ok).Exit);
        var lines = File.ReadAllLines(ok);
        var dataLine = Array.FindIndex(lines, l => l.StartsWith("10,", StringComparison.Ordinal));
        Assert.True(dataLine > 0);
        var cells = lines[dataLine].Split(',');
        cells[3] = "abc";
        lines[dataLine] = string.Join(',', cells);
        File.WriteAllLines(csv, lines);
        var (exit, _, error) = CliRunner.Run("info", csv);
        Assert.Equal(2, exit);
        Assert.Contains("line " + (dataLine + 1), error, StringComparison.Ordinal);
    }

    [Theory]
    [InlineData("info")]
    [InlineData("convert")]
    [InlineData("synth")]
    [InlineData("repair")]
    [InlineData("evaluate")]
    [InlineData("bench")]
    public void Help_OnEveryVerb_ExitsWith0(string verb)
    {
        var (exit, output, _) = CliRunner.Run(verb, "--help");
        Assert.Equal(0, exit);
        Assert.Contains("Usage:", output, StringComparison.Ordinal);
    }

    [Fact]
    public void UnknownOption_ExitsWith2()
    {
        var (exit, _, error) = CliRunner.Run("info", Tennis, "--no-such-option");
        Assert.Equal(2, exit);
        Assert.Contains("--no-such-option", error, StringComparison.Ordinal);
    }
}
