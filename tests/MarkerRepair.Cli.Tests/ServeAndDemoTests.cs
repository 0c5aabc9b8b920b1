using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.Cli.Tests;

public sealed class ServeAndDemoTests
{
    [Fact]
    public void Serve_OnAnAddressThatIsNotLocal_ExitsWith2()
    {
        using var dir = new TempDir();
        var take = dir.File("t.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", take, "--seconds", "2").Exit);
        // TEST-NET-3 (RFC 5737): never an address of this machine.
        var (exit, _, error) = CliRunner.Run("serve", take, "--address", "203.0.113.7", "--command-port", "0", "--data-port", "0");
        Assert.Equal(2, exit);
        Assert.Contains("203.0.113.7", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Serve_OnACommandPortInUse_ExitsWith2()
    {
        using var dir = new TempDir();
        var take = dir.File("t.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", take, "--seconds", "2").Exit);
        using var taken = new Socket(AddressFamily.InterNetwork, SocketType.Dgram, ProtocolType.Udp);
        taken.Bind(new IPEndPoint(IPAddress.Loopback, 0));
        var port = ((IPEndPoint)taken.LocalEndPoint!).Port;
        var (exit, _, error) = CliRunner.Run("serve", take, "--address", "127.0.0.1", "--command-port", port.ToString(System.Globalization.CultureInfo.InvariantCulture), "--data-port", "0");
        Assert.Equal(2, exit);
        Assert.Contains(port.ToString(System.Globalization.CultureInfo.InvariantCulture), error, StringComparison.Ordinal);
    }

    [Fact]
    public void Serve_UnicastAndMulticastTogether_ExitsWith2()
    {
        var (exit, _, error) = CliRunner.Run("serve", "x.c3d", "--unicast", "--multicast", "239.255.42.99");
        Assert.Equal(2, exit);
        Assert.Contains("--unicast", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Serve_ShortTake_StreamsToTheEndAndExitsWith0()
    {
        using var dir = new TempDir();
        var take = dir.File("t.c3d");
        Assert.Equal(0, CliRunner.Run("synth", "-o", take, "--seconds", "1", "--rate", "100").Exit);
        var (exit, _, error) = CliRunner.Run("serve", take, "--address", "127.0.0.1", "--command-port", "0", "--data-port", "0", "--unicast", "--speed", "4");
        Assert.True(exit == 0, error);
        Assert.Contains("100 frames sent", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Live_WithoutUpstream_ExitsWith2()
    {
        var (exit, _, error) = CliRunner.Run("live", "--command-port", "0", "--data-port", "0");
        Assert.Equal(2, exit);
        Assert.Contains("--upstream", error, StringComparison.Ordinal);
    }

    [Fact]
    public void Demo_WithTheShippedTake_RepairsItAndScoresItAgainstTheTruth()
    {
        using var dir = new TempDir();
        var sample = Path.Combine(MarkerRepair.Tests.SharedData.RepoRoot(), "samples", "takes", "walk-120hz.c3d");
        var (exit, output, error) = CliRunner.Run("demo", "--input", sample, "--out", dir.Path, "--network-seconds", "3");
        Assert.True(exit == 0, error);
        Assert.Contains("score:", output, StringComparison.Ordinal);
        Assert.Contains("live:", output, StringComparison.Ordinal);
        Assert.True(File.Exists(Path.Combine(dir.Path, "repaired.c3d")));
        Assert.True(File.Exists(Path.Combine(dir.Path, "report.json")));
        Assert.NotEmpty(Directory.GetFiles(Path.Combine(dir.Path, "plots"), "*.png"));
        // Every hidden sample that reached the client through the relay carries the occluded and model-solved bits.
        var live = output.Split('\n').Single(l => l.StartsWith("live:", StringComparison.Ordinal));
        var parts = live.Split(' ', StringSplitOptions.RemoveEmptyEntries);
        var arrivedIndex = Array.IndexOf(parts, "hidden") - 3;
        var arrivedRepaired = long.Parse(parts[arrivedIndex], System.Globalization.CultureInfo.InvariantCulture);
        Assert.True(arrivedRepaired > 0, live);
        Assert.Contains($"{arrivedRepaired} of them flagged occluded + model-solved", live, StringComparison.Ordinal);
    }
}
