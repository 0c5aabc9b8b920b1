using System.Diagnostics;
using System.Globalization;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Repair;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Relay;
using MarkerRepair.NatNet.Transport.Server;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// The relay latency benchmark (<c>markerrepair bench relay</c>), all on 127.0.0.1 in one process:
/// <list type="bullet">
/// <item>an upstream <see cref="NatNetServer"/> (NatNet 4.1) answers the relay's CONNECT and model-definition
/// requests; the frames themselves (synthetic actors, markers hidden in staggered gaps) come from one sender
/// socket on the benchmark thread, paced at the rate by a sleep-then-spin wait;</item>
/// <item>every frame is sent twice from that socket, alternating which goes first: to the upstream socket of a
/// <see cref="NatNetRelay"/> running a <see cref="NatNetRepairProcessor"/>, whose downstream server sends
/// it to a receiver registered by CONNECT; and to a <see cref="BareForwarder"/> (receive, send unchanged)
/// that sends it to a second receiver;</item>
/// <item>each send is stamped (Stopwatch) in a table by frame number just before it leaves; each receiver
/// stamps the datagram as it leaves its socket: the difference is the end-to-end latency of that path;
/// the relay's own histogram gives the in-process part (arrival of the upstream datagram to the send of the
/// repaired one).</item>
/// </list>
/// The first <see cref="RelayBenchOptions.WarmupSeconds"/> are not measured. Threads: sender (the caller's),
/// the relay's receive thread, the forwarder's, two receivers; on a shared machine the figures are noisy,
/// which is why the relay is compared with the forwarder in the same run.
/// </summary>
public static class RelayLatencyBench
{
    private static readonly TimeSpan SetupTimeout = TimeSpan.FromSeconds(10);
    private static readonly TimeSpan DrainTimeout = TimeSpan.FromSeconds(1);

    /// <summary>Runs the benchmark (blocks for about the warm-up plus <see cref="RelayBenchOptions.Seconds"/>) and returns the figures.</summary>
    /// <param name="o">What to run.</param>
    /// <param name="log">Progress and warnings (one line each).</param>
    /// <exception cref="ArgumentOutOfRangeException">An option is out of range (the message names it).</exception>
    /// <exception cref="TimeoutException">The loopback setup did not complete (relay not connected).</exception>
    public static RelayBenchResult Run(RelayBenchOptions o, TextWriter log)
    {
        ArgumentNullException.ThrowIfNull(o);
        ArgumentNullException.ThrowIfNull(log);
        o.Validate();
        log = TextWriter.Synchronized(log);
        var rate = o.EffectiveRateHz;
        var markers = o.EffectiveMarkers;
        var source = new BenchFrameSource(markers, rate, o.MarkersPerActor, o.OccludedFraction);
        var warmupFrames = (int)Math.Round(o.WarmupSeconds * rate);
        var measuredFrames = Math.Max(1, (int)Math.Round(o.Seconds * rate));
        var firstMeasured = warmupFrames + 1;
        var lastFrame = warmupFrames + measuredFrames;
        var relayTicks = new long[lastFrame + 1];
        var forwarderTicks = new long[lastFrame + 1];
        var version = NatNetVersion.V4_1;
        NatNetLogHandler warnings = (level, message) =>
        {
            if (level >= NatNetLogLevel.Warning)
            {
                log.WriteLine(message);
            }
        };

        using var upstream = new NatNetServer(new NatNetServerOptions
        {
            Address = IPAddress.Loopback,
            CommandPort = 0,
            DataPort = 0,
            Mode = NatNetStreamingMode.Unicast,
            NatNetVersion = version,
            AppName = "MarkerRepair bench sender",
            Log = warnings,
        });
        upstream.SetModelDefinitions(source.Definitions);
        upstream.FrameRateHz = (float)rate;
        upstream.Start();

        var processor = new NatNetRepairProcessor(o.Repair ?? RepairOptions.Default, o.StageFactory);
        using var relay = new NatNetRelay(new NatNetRelayOptions
        {
            Upstream = new NatNetClientOptions
            {
                ServerAddress = IPAddress.Loopback,
                ServerCommandPort = upstream.CommandEndPoint.Port,
                LocalAddress = IPAddress.Loopback,
            },
            Downstream = new NatNetServerOptions
            {
                Address = IPAddress.Loopback,
                CommandPort = 0,
                DataPort = 0,
                Mode = NatNetStreamingMode.Unicast,
            },
            Processor = processor,
            Log = warnings,
        });
        relay.Start();
        WaitFor(() => relay.Upstream.State == NatNetConnectionState.Connected && relay.Upstream.ModelDefinitions is not null
            && relay.Downstream.Version == version, "the relay to connect to the bench sender and get its model definitions");

        using var relayReceiver = new BenchReceiver("bench relay receiver", relayTicks, firstMeasured, relay.Downstream.CommandEndPoint);
        using var forwarderReceiver = new BenchReceiver("bench forwarder receiver", forwarderTicks, firstMeasured, null);
        using var forwarder = new BareForwarder(forwarderReceiver.LocalEndPoint);
        relayReceiver.Start();
        forwarderReceiver.Start();
        forwarder.Start();
        WaitFor(() => relayReceiver.Connected && relay.Downstream.ClientCount > 0, "the receiver to connect to the relay");

        using var sender = UdpSockets.Bind(new IPEndPoint(IPAddress.Loopback, 0), "bench sender socket", reuseAddress: false);
        var relayTarget = relay.Upstream.LocalCommandEndPoint!.Serialize();
        var forwarderTarget = forwarder.LocalEndPoint.Serialize();

        log.WriteLine(string.Create(CultureInfo.InvariantCulture,
            $"relay bench: {rate:0.###} Hz, {markers} markers in {source.ActorCount} actor(s), {o.WarmupSeconds:0.###} s warm-up then {o.Seconds:0.###} s measured"));

        var frame = new FrameOfData();
        var packet = new byte[NatNetLimits.MaxPacketBytes];
        var frameBytes = 0;
        long late = 0;
        long statsDroppedAtStart = 0;
        long repairedAtStart = 0;
        long framesRepairedAtStart = 0;
        var frequency = Stopwatch.Frequency;
        var period = frequency / rate;
        var start = Stopwatch.GetTimestamp();
        long scheduled = 0;
        var nextProgress = start + 10 * frequency;
        for (var f = 1; f <= lastFrame; f++)
        {
            if (f == firstMeasured)
            {
                // Let the last warm-up frame leave the relay (at most 50 ms), so the counts start clean.
                var settle = Stopwatch.GetTimestamp() + Stopwatch.Frequency / 20;
                while (relay.Statistics.FramesOut + relay.Statistics.FramesDropped < warmupFrames && Stopwatch.GetTimestamp() < settle)
                {
                    Thread.Yield();
                }
                relay.Latency.Reset();
                statsDroppedAtStart = relay.Statistics.FramesDropped;
                repairedAtStart = processor.MarkersRepaired;
                framesRepairedAtStart = processor.FramesProcessed;
            }
            source.Fill(frame, f);
            var written = frame.TryWrite(packet, version);
            if (!written.IsSuccess)
            {
                throw new InvalidOperationException("the bench frame cannot be encoded: " + written);
            }
            frameBytes = Math.Max(frameBytes, written.BytesWritten);
            var datagram = packet.AsSpan(0, written.BytesWritten);

            var due = start + (long)(scheduled * period);
            WaitUntil(due);
            var now = Stopwatch.GetTimestamp();
            if (f >= firstMeasured && now - due > period)
            {
                late++;
            }
            if ((f & 1) == 0)
            {
                Send(sender, datagram, relayTarget, relayTicks, f);
                Send(sender, datagram, forwarderTarget, forwarderTicks, f);
            }
            else
            {
                Send(sender, datagram, forwarderTarget, forwarderTicks, f);
                Send(sender, datagram, relayTarget, relayTicks, f);
            }
            scheduled++;
            if (now - due > frequency / 10)
            {
                // A stall of over 100 ms (the machine is busy): restart the schedule rather than burst.
                start = Stopwatch.GetTimestamp();
                scheduled = 0;
            }
            if (now > nextProgress)
            {
                nextProgress = now + 10 * frequency;
                log.WriteLine(string.Create(CultureInfo.InvariantCulture,
                    $"  {f - warmupFrames} of {measuredFrames} frames sent; {relay.FormatStatus()}"));
            }
        }

        var drainUntil = Stopwatch.GetTimestamp() + (long)(DrainTimeout.TotalSeconds * frequency);
        while ((relayReceiver.Received < measuredFrames || forwarderReceiver.Received < measuredFrames) && Stopwatch.GetTimestamp() < drainUntil)
        {
            Thread.Sleep(5);
        }

        var result = new RelayBenchResult
        {
            RateHz = rate,
            Markers = markers,
            Actors = source.ActorCount,
            Seconds = measuredFrames / rate,
            WarmupSeconds = warmupFrames / rate,
            Stress = o.Stress,
            FrameBytes = frameBytes,
            RelayInProcess = relay.Latency.Summarize(),
            RelayEndToEnd = relayReceiver.Latency.Summarize(),
            ForwarderEndToEnd = forwarderReceiver.Latency.Summarize(),
            FramesSent = measuredFrames,
            RelayFramesReceived = relayReceiver.Received,
            ForwarderFramesReceived = forwarderReceiver.Received,
            RelayFramesDroppedInside = relay.Statistics.FramesDropped - statsDroppedAtStart,
            SenderLateFrames = late,
            MarkersRepaired = processor.MarkersRepaired - repairedAtStart,
            FramesRepaired = processor.FramesProcessed - framesRepairedAtStart,
        };
        if (relayReceiver.Duplicates + forwarderReceiver.Duplicates > 0)
        {
            log.WriteLine(string.Create(CultureInfo.InvariantCulture,
                $"warning: duplicated frames (relay {relayReceiver.Duplicates}, forwarder {forwarderReceiver.Duplicates})"));
        }
        return result;
    }

    private static void Send(Socket socket, ReadOnlySpan<byte> datagram, SocketAddress target, long[] ticks, int frameNumber)
    {
        Volatile.Write(ref ticks[frameNumber], Stopwatch.GetTimestamp());
        try
        {
            socket.SendTo(datagram, SocketFlags.None, target);
        }
        catch (SocketException)
        {
            // Counted as a drop by the receiver.
        }
    }

    /// <summary>Sleeps while more than about a millisecond and a half is left, then spins (yielding) to the tick.</summary>
    private static void WaitUntil(long due)
    {
        var sleepAbove = Stopwatch.Frequency * 3 / 2000;
        var spinner = default(SpinWait);
        while (true)
        {
            var remaining = due - Stopwatch.GetTimestamp();
            if (remaining <= 0)
            {
                return;
            }
            if (remaining > sleepAbove)
            {
                Thread.Sleep(1);
            }
            else
            {
                spinner.SpinOnce(sleep1Threshold: -1);
            }
        }
    }

    private static void WaitFor(Func<bool> condition, string what)
    {
        var until = Stopwatch.GetTimestamp() + (long)(SetupTimeout.TotalSeconds * Stopwatch.Frequency);
        while (!condition())
        {
            if (Stopwatch.GetTimestamp() > until)
            {
                throw new TimeoutException(string.Create(CultureInfo.InvariantCulture,
                    $"relay bench: timed out after {SetupTimeout.TotalSeconds:0} s waiting for {what}"));
            }
            Thread.Sleep(10);
        }
    }
}
