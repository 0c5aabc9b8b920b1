using System.Globalization;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Recording;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>
/// The live relay: an upstream <see cref="NatNetClient"/> feeds every frame through an
/// <see cref="IFrameProcessor"/> into a downstream <see cref="NatNetServer"/>. Model definitions, the
/// NatNet version (unless configured), the frame rate and the analog sample count are taken from the
/// upstream; Motive-changing requests are forwarded when allowed. Per frame it measures the added
/// latency (arrival of the upstream datagram to the send of the repaired one) into
/// <see cref="Latency"/> and counts frames in, out and dropped. With a record path, every raw upstream
/// packet is kept in a <see cref="RawRecordingFormat"/> file, flushed every second and on dispose.
/// <para>Threading: frames are processed on the client's receive thread; no allocation per frame in
/// steady state. Construct, <see cref="Start"/>, then <see cref="Dispose"/> from one thread.</para>
/// </summary>
public sealed class NatNetRelay : IDisposable
{
    private readonly NatNetRelayOptions _options;
    private readonly TimeProvider _time;
    private readonly IFrameProcessor _processor;
    private readonly NatNetLogHandler? _log;
    private readonly bool _followUpstreamVersion;
    private readonly CancellationTokenSource _stopping = new();
    private ModelDefinitionsMessage? _definitions;
    private bool _disposed;

    /// <summary>Creates the relay (nothing is bound until <see cref="Start"/>).</summary>
    public NatNetRelay(NatNetRelayOptions options)
    {
        ArgumentNullException.ThrowIfNull(options);
        _options = options;
        _time = options.Time ?? TimeProvider.System;
        _processor = options.Processor ?? PassThroughFrameProcessor.Instance;
        _log = options.Log;
        _followUpstreamVersion = options.Downstream.NatNetVersion is null;
        var upstreamMulticast = options.Upstream.ConnectionType == NatNetConnectionType.Multicast;
        if (upstreamMulticast && (options.Downstream.Mode & NatNetStreamingMode.Multicast) != 0
            && options.Downstream.MulticastGroup.Equals(options.Upstream.MulticastGroup)
            && (options.Downstream.MulticastPort ?? options.Downstream.DataPort) == options.Upstream.DataPort)
        {
            throw new NatNetBindException(
                string.Create(CultureInfo.InvariantCulture,
                    $"the relay would multicast its repaired frames to the group it listens to upstream ({options.Upstream.MulticastGroup}:{options.Upstream.DataPort}): choose another downstream multicast group or data port"),
                new System.Net.IPEndPoint(options.Downstream.MulticastGroup, options.Upstream.DataPort), NatNetBindFailure.PortInUse, null);
        }
        Upstream = new NatNetClient(options.Upstream with
        {
            Time = options.Upstream.Time ?? _time,
            Log = options.Upstream.Log ?? Prefixed("upstream: "),
        });
        Downstream = new NatNetServer(options.Downstream with
        {
            Time = options.Downstream.Time ?? _time,
            Log = options.Downstream.Log ?? Prefixed("downstream: "),
            AllowForwarding = options.AllowForwarding || options.Downstream.AllowForwarding,
            ReuseDataPort = options.Downstream.ReuseDataPort
                ?? ((options.Downstream.Mode & NatNetStreamingMode.Multicast) != 0 || (upstreamMulticast && options.Downstream.DataPort == options.Upstream.DataPort)),
            Forwarder = ForwardAsync,
        });
        Latency = new LatencyHistogram(_time.TimestampFrequency);
        Upstream.FrameReceived += OnFrame;
        Upstream.ModelDefinitionsReceived += OnModelDefinitions;
        Upstream.ServerInfoReceived += OnServerInfo;
        Upstream.StateChanged += OnUpstreamState;
    }

    /// <summary>The upstream client.</summary>
    public NatNetClient Upstream { get; }

    /// <summary>The downstream server.</summary>
    public NatNetServer Downstream { get; }

    /// <summary>The raw recording, when recording.</summary>
    public RawRecordingWriter? Recording { get; private set; }

    /// <summary>Added latency per frame: upstream datagram arrival to downstream send, ticks of the relay's clock.</summary>
    public LatencyHistogram Latency { get; }

    /// <summary>Frame counters.</summary>
    public NatNetRelayStatistics Statistics { get; } = new();

    /// <summary>
    /// Opens the recording (if any), binds the downstream server (throws <see cref="NatNetBindException"/>
    /// when a port is taken or an address is not local) and starts the upstream client, which keeps
    /// trying until the upstream answers.
    /// </summary>
    public void Start()
    {
        ObjectDisposedException.ThrowIf(_disposed, this);
        if (_options.RecordPath is { } path)
        {
            Recording = new RawRecordingWriter(path, _time);
            Upstream.RawPacketReceived += OnRawPacket;
            Log(NatNetLogLevel.Information, "recording raw upstream packets to " + path);
        }
        Downstream.Start();
        Upstream.Start();
    }

    /// <summary>A one-line status: frames in/out/dropped, latency p50/p99/max (allocates).</summary>
    public string FormatStatus()
    {
        var l = Latency.Summarize();
        return string.Create(CultureInfo.InvariantCulture,
            $"upstream {Upstream.State}, frames in {Statistics.FramesIn}, out {Statistics.FramesOut}, dropped {Statistics.FramesDropped}, clients {Downstream.ClientCount}, added latency p50 {l.P50Microseconds:0} us p99 {l.P99Microseconds:0} us max {l.MaxMicroseconds:0} us");
    }

    /// <summary>Stops the client and server and flushes and closes the recording.</summary>
    public void Dispose()
    {
        if (_disposed)
        {
            return;
        }
        _disposed = true;
        _stopping.Cancel();
        Upstream.FrameReceived -= OnFrame;
        Upstream.Dispose();
        Downstream.Dispose();
        Recording?.Dispose();
        _stopping.Dispose();
    }

    private void OnFrame(FrameOfData frame, in NatNetFrameTiming timing)
    {
        Interlocked.Increment(ref Statistics._framesIn);
        try
        {
            _processor.Process(frame, Volatile.Read(ref _definitions));
        }
        catch (Exception e)
        {
            Interlocked.Increment(ref Statistics._processorErrors);
            Interlocked.Increment(ref Statistics._framesDropped);
            if (Statistics.ProcessorErrors <= 10)
            {
                Log(NatNetLogLevel.Error, string.Create(CultureInfo.InvariantCulture, $"frame {frame.FrameNumber} dropped: the frame processor threw {e.GetType().Name}: {e.Message}"));
            }
            return;
        }
        var result = Downstream.SendFrame(frame);
        var sent = _time.GetTimestamp();
        if (result.IsSuccess)
        {
            Interlocked.Increment(ref Statistics._framesOut);
            Latency.Record(sent - timing.ReceiveTimestamp);
        }
        else
        {
            Interlocked.Increment(ref Statistics._framesDropped);
        }
    }

    private void OnRawPacket(ReadOnlySpan<byte> packet, long receiveTimestamp) => Recording?.Write(packet, receiveTimestamp);

    private void OnModelDefinitions(ModelDefinitionsMessage definitions)
    {
        Volatile.Write(ref _definitions, definitions);
        Downstream.SetModelDefinitions(definitions);
    }

    private void OnServerInfo(ServerInfoMessage info)
    {
        var version = info.Sender.NatNetVersion;
        if (_followUpstreamVersion && version.IsSupported && version.IsAtLeast(2, 5) && Downstream.Version != version)
        {
            Downstream.Version = version;
            Log(NatNetLogLevel.Information, "serving NatNet " + version + " (the upstream's)");
        }
    }

    private void OnUpstreamState(NatNetConnectionState state)
    {
        if (state == NatNetConnectionState.Connected)
        {
            _ = QueryUpstreamSettingsAsync();
        }
    }

    private async Task QueryUpstreamSettingsAsync()
    {
        try
        {
            var rate = await Upstream.SendRequestAsync("FrameRate", _options.UpstreamRequestTimeout, 2, _stopping.Token).ConfigureAwait(false);
            if (rate is { Status: NatNetRequestStatus.Answered, Response: { Kind: NatNetResponseKind.Value } r } && float.IsFinite(r.ValueAsSingle))
            {
                Downstream.FrameRateHz = r.ValueAsSingle;
            }
            var analog = await Upstream.SendRequestAsync("AnalogSamplesPerMocapFrame", _options.UpstreamRequestTimeout, 2, _stopping.Token).ConfigureAwait(false);
            if (analog is { Status: NatNetRequestStatus.Answered, Response: { Kind: NatNetResponseKind.Value } a })
            {
                Downstream.AnalogSamplesPerMocapFrame = a.Value;
            }
        }
        catch (Exception e) when (e is OperationCanceledException or ObjectDisposedException)
        {
        }
    }

    private async Task<ResponseMessage?> ForwardAsync(string command, CancellationToken cancellationToken)
    {
        var result = await Upstream.SendRequestAsync(command, _options.UpstreamRequestTimeout, 1, cancellationToken).ConfigureAwait(false);
        return result.Status == NatNetRequestStatus.Answered ? result.Response : null;
    }

    private NatNetLogHandler? Prefixed(string prefix)
    {
        var log = _log;
        return log is null ? null : (level, message) => log(level, prefix + message);
    }

    private void Log(NatNetLogLevel level, string message) => _log?.Invoke(level, message);
}
