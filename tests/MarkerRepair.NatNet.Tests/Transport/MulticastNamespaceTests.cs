using System.Diagnostics;
using System.Globalization;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>
/// Multicast end to end. Linux does not deliver multicast to a socket bound to 127.0.0.1, and a test must not
/// send to a group on the real network, so on Linux the test re-runs itself (this one test, through
/// <c>dotnet vstest</c> on the already built assembly) inside a private network namespace made with
/// <c>unshare -n</c>, where <c>lo</c> is brought up and 224.0.0.0/4 routed to it; the server sends from
/// interface 127.0.0.1 and the client listens on 0.0.0.0. The child writes its findings to a file the
/// parent checks. Elsewhere (Windows, macOS) the body runs in-process on loopback.
/// </summary>
[Collection(LoopbackTestGroup.Name)]
public sealed class MulticastNamespaceTests
{
    private const string ChildVariable = "MARKERREPAIR_NETNS_CHILD";
    private const string ResultVariable = "MARKERREPAIR_NETNS_RESULT";

    [Fact]
    public void Multicast_FramesReachJoinedClients_AndUnicastClientsToo_InAPrivateNetworkNamespace()
    {
        if (Environment.GetEnvironmentVariable(ChildVariable) == "1" || !OperatingSystem.IsLinux())
        {
            var summary = RunBody();
            var result = Environment.GetEnvironmentVariable(ResultVariable);
            if (result is not null)
            {
                File.WriteAllText(result, summary);
            }
            return;
        }
        var resultFile = Path.Combine(Path.GetTempPath(), "mr-netns-" + Guid.NewGuid().ToString("N") + ".txt");
        try
        {
            var (exit, output) = RunInNamespace(resultFile);
            Assert.True(exit == 0, $"the namespaced run failed (exit {exit}):\n{output}");
            Assert.True(File.Exists(resultFile), "the namespaced run wrote no result (did the filter match the test?):\n" + output);
            var summary = File.ReadAllText(resultFile);
            Assert.StartsWith("ok", summary, StringComparison.Ordinal);
        }
        finally
        {
            File.Delete(resultFile);
        }
    }

    /// <summary>The multicast test itself: a server in Both mode, one multicast and one unicast client.</summary>
    private static string RunBody()
    {
        var group = IPAddress.Parse("239.255.42.99");
        var multicastPort = FreeUdpPort();
        using var server = new NatNetServer(new NatNetServerOptions
        {
            Address = IPAddress.Loopback,
            CommandPort = 0,
            // The same port for the server's data socket and the client's multicast listener, as with Motive's
            // 1511 on one machine: both sockets share it (SO_REUSEADDR).
            DataPort = multicastPort,
            Mode = NatNetStreamingMode.Both,
            MulticastGroup = group,
            MulticastInterface = IPAddress.Loopback,
        });
        server.Start();
        server.SetModelDefinitions(TestFrames.Definitions());
        using var pump = new FramePump(server);
        using var multicast = new NatNetClient(Loopback.ClientOptions(server) with
        {
            ConnectionType = NatNetConnectionType.Multicast,
            MulticastGroup = group,
            DataPort = multicastPort,
        });
        using var unicast = Loopback.Client(server);
        var multicastFrames = 0;
        var unicastFrames = 0;
        var lastMulticastFrame = 0;
        multicast.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) =>
        {
            lastMulticastFrame = f.FrameNumber;
            Interlocked.Increment(ref multicastFrames);
        };
        unicast.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) => Interlocked.Increment(ref unicastFrames);
        multicast.Start();
        unicast.Start();
        Wait.For(() => Volatile.Read(ref multicastFrames) > 40 && Volatile.Read(ref unicastFrames) > 40 && multicast.ModelDefinitions is not null,
            TimeSpan.FromSeconds(4), "frames to the multicast and the unicast client");
        var info = multicast.ServerInfo!;
        Assert.True(info.ConnectionInfo!.Value.IsMulticast);
        Assert.Equal(group, info.ConnectionInfo.Value.MulticastGroup);
        Assert.Equal(NatNetConnectionState.Connected, multicast.State);
        // The multicast client did not register for unicast (it sends no KEEPALIVE), so only one unicast client.
        Assert.Single(server.Clients);
        Assert.InRange(lastMulticastFrame, pump.Sent - 50, pump.Sent);
        return string.Create(CultureInfo.InvariantCulture, $"ok multicast={multicastFrames} unicast={unicastFrames}");
    }

    private static int FreeUdpPort()
    {
        using var probe = new Socket(AddressFamily.InterNetwork, SocketType.Dgram, ProtocolType.Udp);
        probe.Bind(new IPEndPoint(IPAddress.Any, 0));
        return ((IPEndPoint)probe.LocalEndPoint!).Port;
    }

    private static (int Exit, string Output) RunInNamespace(string resultFile)
    {
        var assembly = typeof(MulticastNamespaceTests).Assembly.Location;
        var test = typeof(MulticastNamespaceTests).FullName + "." + nameof(Multicast_FramesReachJoinedClients_AndUnicastClientsToo_InAPrivateNetworkNamespace);
        var dotnet = Environment.GetEnvironmentVariable("DOTNET_HOST_PATH");
        if (string.IsNullOrEmpty(dotnet) || !File.Exists(dotnet))
        {
            dotnet = Environment.ProcessPath is { } p && Path.GetFileNameWithoutExtension(p) == "dotnet" ? p : "dotnet";
        }
        var script = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec \"$0\" vstest \"$1\" \"--TestCaseFilter:FullyQualifiedName=$2\"";
        var start = new ProcessStartInfo("unshare")
        {
            RedirectStandardOutput = true,
            RedirectStandardError = true,
            UseShellExecute = false,
        };
        foreach (var arg in new[] { "-n", "--", "sh", "-c", script, dotnet, assembly, test })
        {
            start.ArgumentList.Add(arg);
        }
        start.Environment[ChildVariable] = "1";
        start.Environment[ResultVariable] = resultFile;
        start.Environment["DOTNET_CLI_TELEMETRY_OPTOUT"] = "1";
        start.Environment["DOTNET_NOLOGO"] = "1";
        using var process = Process.Start(start) ?? throw new InvalidOperationException("cannot start unshare");
        var stdout = process.StandardOutput.ReadToEndAsync();
        var stderr = process.StandardError.ReadToEndAsync();
        if (!process.WaitForExit(TimeSpan.FromSeconds(60)))
        {
            process.Kill(entireProcessTree: true);
            return (-1, "timed out after 60 s\n" + stdout.Result + stderr.Result);
        }
        return (process.ExitCode, stdout.Result + stderr.Result);
    }
}
