using System.Text.Json;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;
using MarkerRepair.Tests;

namespace MarkerRepair.Cli.Tests;

public sealed class SynthRepairEvaluateTests
{
    [Fact]
    public void Synth_SameSeed_WritesIdenticalFiles_AndTheTruthBeside()
    {
        using var dir = new TempDir();
        Assert.Equal(0, CliRunner.Run("synth", "-o", dir.File("a.c3d"), "--seconds", "5", "--seed", "4").Exit);
        Assert.Equal(0, CliRunner.Run("synth", "-o", dir.File("b.c3d"), "--seconds", "5", "--seed", "4").Exit);
        Assert.Equal(0, CliRunner.Run("synth", "-o", dir.File("c.c3d"), "--seconds", "5", "--seed", "5").Exit);
        Assert.True(File.Exists(dir.File("a.truth.c3d")));
        Assert.Equal(File.ReadAllBytes(dir.File("a.c3d")), File.ReadAllBytes(dir.File("b.c3d")));
        Assert.NotEqual(File.ReadAllBytes(dir.File("a.c3d")), File.ReadAllBytes(dir.File("c.c3d")));
        var take = TakeFiles.Read(dir.File("a.c3d"));
        var truth = TakeFiles.Read(dir.File("a.truth.c3d"));
        Assert.InRange(take.MarkerCount, 37, 45);
        Assert.Equal(600, take.FrameCount);
        Assert.Equal(120, take.FrameRateHz, 9);
        Assert.Contains(take.Positions, p => !p.IsValid);
        Assert.DoesNotContain(truth.Positions, p => !p.IsValid);
    }

    [Fact]
    public void Repair_KeepsEveryMarkerAndFrame_WritesReportAndPlots()
    {
        using var dir = new TempDir();
        var input = dir.File("take.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", input, "--seconds", "8", "--seed", "2").Exit);
        var output = dir.File("repaired.csv");
        var report = dir.File("report.json");
        var plots = dir.File("plots");
        var (exit, stdout, error) = CliRunner.Run("repair", input, "-o", output, "--report", report, "--plots", plots);
        Assert.True(exit == 0, error);
        Assert.Contains("filled", stdout, StringComparison.Ordinal);
        var source = TakeFiles.Read(input);
        var repaired = TakeFiles.Read(output);
        Assert.Equal(source.MarkerNames, repaired.MarkerNames);
        Assert.Equal(source.FrameCount, repaired.FrameCount);
        Assert.Equal(LengthUnit.Millimetres, repaired.SourceUnit);
        Assert.True(repaired.Positions.Count(p => !p.IsValid) < source.Positions.Count(p => !p.IsValid));
        using var doc = JsonDocument.Parse(File.ReadAllText(report));
        var markers = doc.RootElement.GetProperty("markers");
        Assert.Equal(source.MarkerCount, markers.GetArrayLength());
        var filled = markers.EnumerateArray().Sum(m => m.GetProperty("filled").GetInt32());
        Assert.True(filled > 0);
        var events = doc.RootElement.GetProperty("events").EnumerateArray().Select(e => e.GetProperty("kind").GetString()).ToHashSet();
        Assert.Contains("gap-start", events);
        Assert.Contains("gap-end", events);
        var pngs = Directory.GetFiles(plots, "*.png");
        Assert.NotEmpty(pngs);
        Assert.All(pngs, p => Assert.Equal(new byte[] { 0x89, (byte)'P', (byte)'N', (byte)'G' }, File.ReadAllBytes(p).AsSpan(0, 4).ToArray()));
    }

    [Fact]
    public void Repair_MissingOutputOption_ExitsWith2()
    {
        var (exit, _, _) = CliRunner.Run("repair", "whatever.c3d");
        Assert.Equal(2, exit);
    }

    [Fact]
    public void Evaluate_SmallRun_PrintsRepairBesideTheReferences()
    {
        using var dir = new TempDir();
        var truth = dir.File("clean.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", truth, "--seconds", "12", "--seed", "3", "--clean").Exit);
        var (exit, output, error) = CliRunner.Run("evaluate", truth, "--scenario", "single,spike", "--gaps", "6,30", "--json");
        Assert.True(exit == 0, error);
        using var doc = JsonDocument.Parse(output);
        var methods = doc.RootElement.GetProperty("rows").EnumerateArray().Select(r => r.GetProperty("method").GetString()).ToHashSet();
        Assert.Contains("realtime", methods);
        Assert.Contains("hold-last", methods);
        Assert.Contains("linear", methods);
    }

    [Fact]
    public void Calibrate_ATakeOfOneFrame_ExitsWith2NamingTheFile_AndWritesNothing()
    {
        using var dir = new TempDir();
        var input = dir.File("one-frame.trc");
        File.WriteAllText(input, string.Join('\n',
            "PathFileType\t4\t(X/Y/Z)\tone-frame.trc",
            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames",
            "100\t100\t1\t4\tmm\t100\t1\t1",
            "Frame#\tTime\tA\t\t\tB\t\t\tC\t\t\tD\t\t",
            "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\tX4\tY4\tZ4",
            "",
            "1\t0.000\t0\t0\t0\t100\t0\t0\t0\t100\t0\t0\t0\t100",
            ""));
        var model = dir.File("model.json");
        var (exit, _, error) = CliRunner.Run("calibrate", input, "-o", model);
        Assert.Equal(2, exit);
        Assert.Contains("one-frame.trc", error, StringComparison.Ordinal);
        Assert.DoesNotContain("internal error", error, StringComparison.Ordinal);
        Assert.False(File.Exists(model));
    }

    [Fact]
    public void Evaluate_ATakeWithoutMarkers_ExitsWith2NamingTheFile()
    {
        // Motive's export of a take with rigid bodies only: frames, and no marker column.
        var input = SharedData.File("takes/motive-csv/test_default.csv");
        var (exit, _, error) = CliRunner.Run("evaluate", input);
        Assert.Equal(2, exit);
        Assert.Contains("test_default.csv", error, StringComparison.Ordinal);
        Assert.Contains("0 markers", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Evaluate_UnknownScenario_ExitsWith2()
    {
        using var dir = new TempDir();
        var truth = dir.File("clean.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", truth, "--seconds", "4", "--clean").Exit);
        var (exit, _, error) = CliRunner.Run("evaluate", truth, "--scenario", "bogus");
        Assert.Equal(2, exit);
        Assert.Contains("bogus", error, StringComparison.Ordinal);
    }
}
