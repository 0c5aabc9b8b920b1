using System.CommandLine;
using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Live;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Recording;
using MarkerRepair.NatNet.Transport.Server;
using MarkerRepair.NatNet.Transport.Streaming;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Verbs;

/// <summary>
/// <c>serve INPUT [--address IP] [--command-port 1510] [--data-port 1511] [--natnet 4.1] [--unicast | --multicast GROUP] [--loop] [--speed X]</c>:
/// a Motive stand-in that streams a recorded take as NatNet frames at its native rate.
/// </summary>
internal static class ServeVerb
{
    public static Command Create(CliConsole console)
    {
        var input = new Argument<string>("INPUT") { Description = "A take (.csv, .c3d, .trc) or a raw recording made by 'live --record' (.mrraw), replayed bit for bit." };
        var address = new Option<string?>("--address") { Description = "Local address to bind (default: all interfaces, as Motive does)." };
        var commandPort = new Option<int>("--command-port") { Description = "Command port (0 picks a free one).", DefaultValueFactory = _ => 1510 };
        var dataPort = new Option<int>("--data-port") { Description = "Data port (0 picks a free one).", DefaultValueFactory = _ => 1511 };
        var natnet = new Option<string>("--natnet") { Description = "NatNet version to speak: 2.5 to 4.2.", DefaultValueFactory = _ => "4.1" };
        var unicast = new Option<bool>("--unicast") { Description = "Unicast only (default: unicast and multicast, like Motive)." };
        var multicast = new Option<string?>("--multicast") { Description = "Multicast only, to this group (Motive's default group is 239.255.42.99).", HelpName = "GROUP" };
        var loop = new Option<bool>("--loop") { Description = "Start again at the end of the take; run until stopped." };
        var speed = new Option<double>("--speed") { Description = "Playback speed (1 = native rate).", DefaultValueFactory = _ => 1.0 };
        var quiet = new Option<bool>("--quiet") { Description = "Log warnings and errors only." };
        var command = new Command(
            "serve",
            "Stream a recorded take as NatNet frames at its native rate, as Motive would: model definitions built from the take " +
            "(a marker set per asset prefix such as 'Derrick:', labeled markers with stable ids), unicast and multicast. " +
            "Z-up takes are turned Y-up (NatNet is metres, Y-up, right-handed). Runs until the take ends (or, with --loop, until stopped); logs to stderr.")
        {
            input, address, commandPort, dataPort, natnet, unicast, multicast, loop, speed, quiet,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var path = parse.GetValue(input)!;
            var log = StderrLog.Create(console.Error, parse.GetValue(quiet) ? NatNetLogLevel.Warning : NatNetLogLevel.Information);
            var options = ServerOptions(
                parse.GetValue(address), parse.GetValue(commandPort), parse.GetValue(dataPort), parse.GetValue(natnet),
                parse.GetValue(unicast), parse.GetValue(multicast), log);
            var x = parse.GetValue(speed);
            if (!(x > 0) || x > 1000)
            {
                throw new UsageException("--speed must be above 0 and at most 1000");
            }
            using var stop = new CtrlC();
            if (IsRawRecording(path))
            {
                using var rawServer = StartServer(options);
                var player = new RawRecordingPlayer(path);
                log(NatNetLogLevel.Information, $"replaying {path} on {rawServer.CommandEndPoint} / {rawServer.DataEndPoint}");
                try
                {
                    player.PlayAsync(rawServer, x, parse.GetValue(loop), stop.Token).GetAwaiter().GetResult();
                }
                catch (OperationCanceledException)
                {
                }
                log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture, $"stopped after {player.FramesSent} packets"));
                return ExitCodes.Ok;
            }
            var take = TakeFiles.Read(path);
            using var streamer = new TakeStreamer(take, new TakeStreamerOptions { Loop = parse.GetValue(loop), Speed = x, Log = log });
            options = options with { RequestHandler = streamer.HandleRequest };
            using var server = StartServer(options);
            log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
                $"serving {path} ({take.FrameCount} frames at {take.FrameRateHz:0.###} Hz, {take.MarkerCount} markers) as NatNet {server.Version} on command {server.CommandEndPoint}, data {server.DataEndPoint}, {options.Mode}"));
            streamer.Start(server);
            try
            {
                streamer.Completion.Wait(stop.Token);
            }
            catch (OperationCanceledException)
            {
            }
            log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture, $"stopped: {streamer.FramesSent} frames sent, {streamer.Loops} loops"));
            return ExitCodes.Ok;
        }));
        return command;
    }

    /// <summary>True when the file starts with the raw-recording magic of <c>live --record</c>.</summary>
    public static bool IsRawRecording(string path)
    {
        if (!File.Exists(path))
        {
            return false;
        }
        Span<byte> head = stackalloc byte[8];
        using var f = File.OpenRead(path);
        return f.ReadAtLeast(head, head.Length, throwOnEndOfStream: false) == head.Length && head.SequenceEqual(RawRecordingFormat.Magic);
    }

    /// <summary>The server options shared by <c>serve</c> and <c>live</c>.</summary>
    public static NatNetServerOptions ServerOptions(
        string? address, int commandPort, int dataPort, string? natnet, bool unicast, string? multicast, NatNetLogHandler log)
    {
        if (unicast && multicast is not null)
        {
            throw new UsageException("--unicast and --multicast exclude each other (give neither to serve both, like Motive)");
        }
        NatNetVersion? version = null;
        if (natnet is not null)
        {
            if (!NatNetVersion.TryParse(natnet, out var v) || v.Major < 2 || v.Major > 4)
            {
                throw new UsageException($"--natnet: '{natnet}' is not a NatNet version from 2.5 to 4.2");
            }
            version = v;
        }
        var group = NetOptions.ParseMulticast(multicast, "--multicast");
        return new NatNetServerOptions
        {
            Address = NetOptions.ParseAddress(address, "--address") ?? System.Net.IPAddress.Any,
            CommandPort = NetOptions.Port(commandPort, "--command-port"),
            DataPort = NetOptions.Port(dataPort, "--data-port"),
            NatNetVersion = version,
            Mode = unicast ? NatNetStreamingMode.Unicast : group is not null ? NatNetStreamingMode.Multicast : NatNetStreamingMode.Both,
            MulticastGroup = group ?? NatNetServerOptions.DefaultMulticastGroup,
            Log = log,
        };
    }

    private static NatNetServer StartServer(NatNetServerOptions options)
    {
        var server = new NatNetServer(options);
        try
        {
            server.Start();
            return server;
        }
        catch (NatNetBindException e)
        {
            server.Dispose();
            throw new UsageException(e.Message, e);
        }
    }
}
