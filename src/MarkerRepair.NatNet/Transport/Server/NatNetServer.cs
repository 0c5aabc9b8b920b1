using System.Globalization;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>
/// A NatNet server, as Motive is one: a command socket (default port 1510) answers CONNECT and
/// DISCOVERY with SERVERINFO, NAT_REQUEST_MODELDEF with the model definitions, NAT_REQUEST with the
/// usual answers ("FrameRate", "AnalogSamplesPerMocapFrame", "CurrentMode", "UnitsToMillimeters",
/// "Bitstream,x.y") or NAT_UNRECOGNIZED_REQUEST, and echo requests with the server clock. Frames
/// (<see cref="SendFrame"/>) go out of the data socket (default port 1511) to every unicast client
/// (at the address and port its CONNECT or KEEPALIVE came from) and to the multicast group.
/// Unicast clients silent for <see cref="NatNetServerOptions.ClientTimeout"/> are dropped.
/// <para>Threading: requests are handled on the server's own receive thread; <see cref="SendFrame"/>
/// may be called from any one thread at a time (calls are serialised by a lock) and allocates nothing in
/// steady state. Errors that a user must fix (port in use, address not local) are thrown by
/// <see cref="Start"/> as <see cref="NatNetBindException"/>.</para>
/// </summary>
public sealed class NatNetServer : IDisposable
{
    /// <summary>The NatNet version spoken when neither the options nor the host set one.</summary>
    public static NatNetVersion DefaultVersion => NatNetVersion.V4_1;

    private const int MaxVersionsPerFrame = 4;
    private const int ModelsChangedFrames = 10;

    private readonly NatNetServerOptions _options;
    private readonly TimeProvider _time;
    private readonly NatNetLogHandler? _log;
    private readonly UnicastClientTable _clients;
    private readonly Lock _sendLock = new();
    private readonly Lock _stateLock = new();
    private readonly byte[] _frameBuffer = new byte[NatNetLimits.MaxPacketBytes];
    private readonly byte[] _lastFrame = new byte[NatNetLimits.MaxPacketBytes];
    private readonly byte[] _replyBuffer = new byte[NatNetLimits.MaxPacketBytes];
    private readonly byte[][] _altBuffers = new byte[MaxVersionsPerFrame][];
    private readonly NatNetVersion[] _altVersions = new NatNetVersion[MaxVersionsPerFrame];
    private readonly int[] _altLengths = new int[MaxVersionsPerFrame];
    private readonly SocketAddress?[] _sendAddresses;
    private readonly NatNetVersion[] _sendVersions;
    private readonly Dictionary<NatNetVersion, byte[]> _modelPackets = [];
    private readonly CancellationTokenSource _stopping = new();
    private readonly NatNetVersion _appVersion;
    private Socket? _command;
    private Socket? _data;
    private DatagramReceiver? _commandReceiver;
    private ITimer? _sweepTimer;
    private SocketAddress? _multicastAddress;
    private ModelDefinitionsMessage? _models;
    private byte[]? _rawModelPacket;
    private NatNetVersion _version;
    private int _lastFrameLength;
    private int _modelsChangedFramesLeft;
    private long _lastTooLargeLog;
    private bool _started;
    private bool _disposed;

    /// <summary>Creates a server; nothing is bound until <see cref="Start"/>.</summary>
    public NatNetServer(NatNetServerOptions options)
    {
        ArgumentNullException.ThrowIfNull(options);
        if (options.MaxClients <= 0)
        {
            throw new ArgumentOutOfRangeException(nameof(options), options.MaxClients, "MaxClients must be positive");
        }
        _options = options;
        _time = options.Time ?? TimeProvider.System;
        _log = options.Log;
        _clients = new UnicastClientTable(options.MaxClients);
        _sendAddresses = new SocketAddress?[options.MaxClients];
        _sendVersions = new NatNetVersion[options.MaxClients];
        _version = options.NatNetVersion ?? DefaultVersion;
        _appVersion = options.AppVersion ?? AssemblyVersion();
    }

    /// <summary>Counters (frames, clients, requests, malformed datagrams by reason).</summary>
    public NatNetServerStatistics Statistics { get; } = new();

    /// <summary>The bound command endpoint (after <see cref="Start"/>; port 0 in the options is resolved here).</summary>
    public IPEndPoint CommandEndPoint { get; private set; } = new(IPAddress.Any, 0);

    /// <summary>The bound data endpoint (after <see cref="Start"/>).</summary>
    public IPEndPoint DataEndPoint { get; private set; } = new(IPAddress.Any, 0);

    /// <summary>The options the server was created with.</summary>
    public NatNetServerOptions Options => _options;

    /// <summary>
    /// The NatNet version spoken: SERVERINFO, and the layout of frames and model definitions for the
    /// multicast group and for clients that connect from now on. Unicast clients already registered keep
    /// the version their SERVERINFO told them (or the one they asked for). Thread-safe.
    /// </summary>
    public NatNetVersion Version
    {
        get
        {
            lock (_stateLock)
            {
                return _version;
            }
        }
        set
        {
            if (!value.IsSupported)
            {
                throw new ArgumentOutOfRangeException(nameof(value), value, "not a NatNet version this codec writes");
            }
            lock (_stateLock)
            {
                if (_version == value)
                {
                    return;
                }
                _version = value;
            }
        }
    }

    /// <summary>The frame rate answered to "FrameRate", Hz.</summary>
    public float FrameRateHz { get; set; }

    /// <summary>Answered to "AnalogSamplesPerMocapFrame".</summary>
    public int AnalogSamplesPerMocapFrame { get; set; }

    /// <summary>Answered to "CurrentMode" as an int32: 0 live, 1 recording, 2 edit (playback).</summary>
    public int CurrentMode { get; set; }

    /// <summary>The unicast clients now registered (allocates a snapshot).</summary>
    public IReadOnlyList<NatNetClientEntry> Clients => _clients.Snapshot();

    /// <summary>Number of unicast clients now registered.</summary>
    public int ClientCount => _clients.Count;

    /// <summary>The model definitions served, or null before the first <see cref="SetModelDefinitions"/>.</summary>
    public ModelDefinitionsMessage? ModelDefinitions
    {
        get
        {
            lock (_stateLock)
            {
                return _models;
            }
        }
    }

    /// <summary>Binds the sockets and starts answering. Throws <see cref="NatNetBindException"/> when a port
    /// is taken or the address is not local.</summary>
    public void Start()
    {
        ObjectDisposedException.ThrowIf(_disposed, this);
        if (_started)
        {
            throw new InvalidOperationException("the server is already started");
        }
        try
        {
            _command = UdpSockets.Bind(new IPEndPoint(_options.Address, _options.CommandPort), "NatNet server command socket", reuseAddress: false);
            var reuse = _options.ReuseDataPort ?? (_options.Mode & NatNetStreamingMode.Multicast) != 0;
            _data = UdpSockets.Bind(new IPEndPoint(_options.Address, _options.DataPort), "NatNet server data socket", reuseAddress: reuse);
            UdpSockets.OnlyJoinedGroups(_data);
            CommandEndPoint = (IPEndPoint)_command.LocalEndPoint!;
            DataEndPoint = (IPEndPoint)_data.LocalEndPoint!;
            if ((_options.Mode & NatNetStreamingMode.Multicast) != 0)
            {
                var iface = _options.MulticastInterface ?? (_options.Address.Equals(IPAddress.Any) ? null : _options.Address);
                UdpSockets.ConfigureMulticastSender(_data, iface, _options.MulticastTimeToLive, "NatNet server data socket");
                _multicastAddress = new IPEndPoint(_options.MulticastGroup, _options.MulticastPort ?? DataEndPoint.Port).Serialize();
            }
        }
        catch
        {
            _command?.Dispose();
            _data?.Dispose();
            _command = null;
            _data = null;
            throw;
        }
        _started = true;
        _commandReceiver = new DatagramReceiver(_command, "NatNet server commands", _time, OnCommandDatagram, OnHandlerError);
        _commandReceiver.Start();
        var sweep = TimeSpan.FromTicks(Math.Clamp(_options.ClientTimeout.Ticks / 4, TimeSpan.TicksPerMillisecond * 50, TimeSpan.TicksPerSecond));
        _sweepTimer = _time.CreateTimer(static s => ((NatNetServer)s!).Sweep(), this, sweep, sweep);
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
            $"NatNet server {_options.AppName} {_appVersion} speaking NatNet {Version}: commands on {CommandEndPoint}, data on {DataEndPoint}, mode {_options.Mode}{(_multicastAddress is null ? "" : " group " + _options.MulticastGroup)}"));
    }

    /// <summary>
    /// Sets the model definitions answered to NAT_REQUEST_MODELDEF. When they replace earlier ones, the
    /// next frames carry the "tracked models changed" bit so clients ask again. Thread-safe; allocates
    /// (encoding per version happens on request).
    /// </summary>
    public void SetModelDefinitions(ModelDefinitionsMessage definitions)
    {
        ArgumentNullException.ThrowIfNull(definitions);
        lock (_stateLock)
        {
            var changed = DefinitionsMayHaveBeenServed();
            _models = definitions;
            _rawModelPacket = null;
            _modelPackets.Clear();
            if (changed)
            {
                _modelsChangedFramesLeft = ModelsChangedFrames;
            }
        }
    }

    /// <summary>Sets a MODELDEF packet (header included) to answer verbatim, e.g. one replayed from a recording.</summary>
    public void SetModelDefinitionsPacket(ReadOnlySpan<byte> packet)
    {
        lock (_stateLock)
        {
            var changed = DefinitionsMayHaveBeenServed();
            _models = null;
            _modelPackets.Clear();
            _rawModelPacket = packet.ToArray();
            if (changed)
            {
                _modelsChangedFramesLeft = ModelsChangedFrames;
            }
        }
    }

    /// <summary>Whether a client may hold definitions that new ones replace: some were set before, or a client is
    /// registered (one that asked before any were set was answered with empty ones, and only the frames' "tracked
    /// models changed" flag makes it ask again). Under <see cref="_stateLock"/>.</summary>
    private bool DefinitionsMayHaveBeenServed() => _models is not null || _rawModelPacket is not null || _clients.Count > 0;

    /// <summary>
    /// Encodes <paramref name="frame"/> (once per bitstream version in use) and sends it to the multicast
    /// group and every unicast client. A frame larger than one datagram is not sent: it is counted in
    /// <see cref="NatNetServerStatistics.FramesTooLarge"/>, logged (at most once a second) and reported
    /// in the result. The frame's <see cref="FrameOfData.Params"/> is left as it was. No allocation.
    /// </summary>
    public NatNetWriteResult SendFrame(FrameOfData frame)
    {
        ArgumentNullException.ThrowIfNull(frame);
        if (!_started || _disposed)
        {
            return new NatNetWriteResult(NatNetWriteStatus.InvalidValue, 0, "NatNetServer.NotStarted");
        }
        lock (_sendLock)
        {
            NatNetVersion version;
            var original = frame.Params;
            lock (_stateLock)
            {
                version = _version;
                if (_modelsChangedFramesLeft > 0)
                {
                    _modelsChangedFramesLeft--;
                    frame.Params = original | FrameParams.TrackedModelsChanged;
                }
            }
            try
            {
                var result = frame.TryWrite(_frameBuffer, version);
                if (!result.IsSuccess)
                {
                    ReportEncodeFailure(frame, version, result);
                    return result;
                }
                var packet = _frameBuffer.AsSpan(0, result.BytesWritten);
                packet.CopyTo(_lastFrame);
                _lastFrameLength = packet.Length;
                SendToMulticast(packet);
                var n = _clients.CopyTo(_sendAddresses, _sendVersions);
                var alternatives = 0;
                for (var i = 0; i < n; i++)
                {
                    var target = _sendAddresses[i]!;
                    _sendAddresses[i] = null;
                    if (_sendVersions[i] == version)
                    {
                        SendData(packet, target);
                        continue;
                    }
                    var alt = AlternativePacket(frame, _sendVersions[i], ref alternatives);
                    if (!alt.IsEmpty)
                    {
                        SendData(alt, target);
                    }
                }
                Interlocked.Increment(ref Statistics._framesSent);
                return result;
            }
            finally
            {
                frame.Params = original;
            }
        }
    }

    /// <summary>
    /// Sends a FRAMEOFDATA packet (header included) exactly as given to the multicast group and every
    /// unicast client, e.g. one replayed from a raw recording. No version adaptation; no allocation.
    /// </summary>
    public bool SendFramePacket(ReadOnlySpan<byte> packet)
    {
        if (!_started || _disposed)
        {
            return false;
        }
        if (packet.Length > NatNetLimits.MaxPacketBytes)
        {
            Interlocked.Increment(ref Statistics._framesTooLarge);
            return false;
        }
        lock (_sendLock)
        {
            packet.CopyTo(_lastFrame);
            _lastFrameLength = packet.Length;
            SendToMulticast(packet);
            var n = _clients.CopyTo(_sendAddresses, _sendVersions);
            for (var i = 0; i < n; i++)
            {
                SendData(packet, _sendAddresses[i]!);
                _sendAddresses[i] = null;
            }
            Interlocked.Increment(ref Statistics._framesSent);
            return true;
        }
    }

    /// <summary>Stops answering and closes the sockets.</summary>
    public void Dispose()
    {
        if (_disposed)
        {
            return;
        }
        _disposed = true;
        _stopping.Cancel();
        _sweepTimer?.Dispose();
        _commandReceiver?.Dispose();
        lock (_sendLock)
        {
            _command?.Dispose();
            _data?.Dispose();
        }
        _stopping.Dispose();
    }

    private ReadOnlySpan<byte> AlternativePacket(FrameOfData frame, NatNetVersion version, ref int used)
    {
        for (var i = 0; i < used; i++)
        {
            if (_altVersions[i] == version)
            {
                return _altLengths[i] > 0 ? _altBuffers[i].AsSpan(0, _altLengths[i]) : default;
            }
        }
        var slot = used < MaxVersionsPerFrame ? used++ : MaxVersionsPerFrame - 1;
        var buffer = _altBuffers[slot] ??= new byte[NatNetLimits.MaxPacketBytes];
        var result = frame.TryWrite(buffer, version);
        _altVersions[slot] = version;
        _altLengths[slot] = result.IsSuccess ? result.BytesWritten : 0;
        if (!result.IsSuccess)
        {
            ReportEncodeFailure(frame, version, result);
            return default;
        }
        return buffer.AsSpan(0, result.BytesWritten);
    }

    private void ReportEncodeFailure(FrameOfData frame, NatNetVersion version, NatNetWriteResult result)
    {
        if (result.Status == NatNetWriteStatus.PayloadTooLarge)
        {
            Interlocked.Increment(ref Statistics._framesTooLarge);
        }
        else
        {
            Interlocked.Increment(ref Statistics._frameEncodeFailures);
        }
        var now = _time.GetTimestamp();
        if (_log is not null && (now - _lastTooLargeLog >= _time.TimestampFrequency || _lastTooLargeLog == 0))
        {
            _lastTooLargeLog = now;
            Log(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture,
                $"frame {frame.FrameNumber} not sent (NatNet {version}): {result} ({frame.LabeledMarkers.Count} labeled markers, {frame.RigidBodies.Count} rigid bodies); one frame must fit one datagram of {NatNetLimits.MaxPayloadBytes} payload bytes"));
        }
    }

    private void SendToMulticast(ReadOnlySpan<byte> packet)
    {
        if (_multicastAddress is not null)
        {
            SendData(packet, _multicastAddress);
        }
    }

    private void SendData(ReadOnlySpan<byte> packet, SocketAddress target)
    {
        try
        {
            _data!.SendTo(packet, SocketFlags.None, target);
            Interlocked.Increment(ref Statistics._datagramsSent);
        }
        catch (SocketException)
        {
            Interlocked.Increment(ref Statistics._sendErrors);
        }
        catch (ObjectDisposedException)
        {
        }
    }

    private void Reply(ReadOnlySpan<byte> packet, SocketAddress target)
    {
        try
        {
            _command!.SendTo(packet, SocketFlags.None, target);
            Interlocked.Increment(ref Statistics._datagramsSent);
        }
        catch (SocketException)
        {
            Interlocked.Increment(ref Statistics._sendErrors);
        }
        catch (ObjectDisposedException)
        {
        }
    }

    private void ReplyMessage<TMessage>(in TMessage message, NatNetVersion version, SocketAddress target)
        where TMessage : INatNetMessage
    {
        var result = message.TryWrite(_replyBuffer, version);
        if (result.IsSuccess)
        {
            Reply(_replyBuffer.AsSpan(0, result.BytesWritten), target);
        }
        else
        {
            Log(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture, $"cannot encode {message.MessageId} for NatNet {version}: {result}"));
        }
    }

    private void OnCommandDatagram(ReadOnlySpan<byte> datagram, SocketAddress from, long timestamp)
    {
        var header = NatNetPacket.TryRead(datagram, out var packet);
        if (!header.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetPacket.Identify(datagram) ?? (NatNetMessageId)ushort.MaxValue, header);
            return;
        }
        var version = Version;
        switch (packet.MessageId)
        {
            case NatNetMessageId.Connect:
                OnConnect(packet.Payload, from, timestamp, version);
                break;
            case NatNetMessageId.Discovery:
                {
                    var r = DiscoveryMessage.TryRead(packet.Payload, version, out _, out _);
                    if (!r.IsSuccess)
                    {
                        Statistics.Malformed.Count(packet.MessageId, r);
                        return;
                    }
                    Interlocked.Increment(ref Statistics._discoveries);
                    ReplyMessage(BuildServerInfo(version), version, from);
                    break;
                }
            case NatNetMessageId.KeepAlive:
                Touch(from, timestamp, version, "KEEPALIVE");
                break;
            case NatNetMessageId.Disconnect:
                if (_clients.Remove(from))
                {
                    Interlocked.Increment(ref Statistics._clientsDropped);
                    Log(NatNetLogLevel.Information, "client " + UdpSockets.ToEndPoint(from) + " disconnected");
                }
                break;
            case NatNetMessageId.RequestModelDef:
                SendModelDefinitions(from, version);
                break;
            case NatNetMessageId.RequestFrameOfData:
                lock (_sendLock)
                {
                    if (_lastFrameLength > 0)
                    {
                        Reply(_lastFrame.AsSpan(0, _lastFrameLength), from);
                    }
                }
                break;
            case NatNetMessageId.Request:
                {
                    RequestMessage.TryRead(packet.Payload, version, out var request, out _);
                    Interlocked.Increment(ref Statistics._requests);
                    OnRequest(request.Command, from, version);
                    break;
                }
            case NatNetMessageId.EchoRequest:
                {
                    var r = EchoRequestMessage.TryRead(packet.Payload, version, out var echo, out _);
                    if (!r.IsSuccess)
                    {
                        Statistics.Malformed.Count(packet.MessageId, r);
                        return;
                    }
                    Interlocked.Increment(ref Statistics._echoes);
                    ReplyMessage(new EchoResponseMessage(echo.ClientTimestamp, timestamp), version, from);
                    break;
                }
            case NatNetMessageId.ServerInfo:
            case NatNetMessageId.Response:
            case NatNetMessageId.ModelDef:
            case NatNetMessageId.FrameOfData:
            case NatNetMessageId.MessageString:
            case NatNetMessageId.DisconnectByTimeout:
            case NatNetMessageId.EchoResponse:
            case NatNetMessageId.UnrecognizedRequest:
                // Server-to-client messages sent to a server: ignored.
                break;
            default:
                Statistics.Malformed.Count(packet.MessageId, NatNetReadResult.Fail(NatNetReadStatus.WrongMessageId, "Packet.MessageId", 0));
                break;
        }
    }

    private void OnConnect(ReadOnlySpan<byte> payload, SocketAddress from, long timestamp, NatNetVersion version)
    {
        var r = ConnectMessage.TryRead(payload, version, out var connect, out _);
        if (!r.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetMessageId.Connect, r);
            return;
        }
        var clientVersion = version;
        if (connect.Options is { } options && !options.BitstreamVersion.IsUnknown && Acceptable(options.BitstreamVersion))
        {
            clientVersion = options.BitstreamVersion;
        }
        var registers = _options.Mode == NatNetStreamingMode.Unicast
            || (_options.Mode == NatNetStreamingMode.Both && _options.RegisterOnConnectWhenMulticast);
        if (registers)
        {
            switch (_clients.Touch(from, timestamp, add: true, clientVersion))
            {
                case UnicastClientTable.TouchResult.Added:
                    Interlocked.Increment(ref Statistics._clientsConnected);
                    Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
                        $"client {UdpSockets.ToEndPoint(from)} connected ({connect.Sender.AppName} {connect.Sender.AppVersion}, NatNet {connect.Sender.NatNetVersion}; streaming {clientVersion})"));
                    break;
                case UnicastClientTable.TouchResult.Known:
                    _clients.SetVersion(from, clientVersion);
                    break;
                case UnicastClientTable.TouchResult.Full:
                    Interlocked.Increment(ref Statistics._clientsRefused);
                    Log(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture,
                        $"client {UdpSockets.ToEndPoint(from)} refused: {_options.MaxClients} clients already connected"));
                    break;
            }
        }
        ReplyMessage(BuildServerInfo(version), version, from);
    }

    private void Touch(SocketAddress from, long timestamp, NatNetVersion version, string what)
    {
        if ((_options.Mode & NatNetStreamingMode.Unicast) == 0)
        {
            return;
        }
        var result = _clients.Touch(from, timestamp, add: true, version);
        if (result == UnicastClientTable.TouchResult.Added)
        {
            Interlocked.Increment(ref Statistics._clientsConnected);
            Log(NatNetLogLevel.Information, "client " + UdpSockets.ToEndPoint(from) + " registered by " + what);
        }
        else if (result == UnicastClientTable.TouchResult.Full)
        {
            Interlocked.Increment(ref Statistics._clientsRefused);
        }
    }

    private void SendModelDefinitions(SocketAddress to, NatNetVersion serverVersion)
    {
        var version = _clients.TryGetVersion(to, out var v) ? v : serverVersion;
        byte[]? packet;
        lock (_stateLock)
        {
            packet = _rawModelPacket;
            if (packet is null && !_modelPackets.TryGetValue(version, out packet))
            {
                var defs = _models ?? new ModelDefinitionsMessage([]);
                var buffer = new byte[NatNetLimits.MaxPacketBytes];
                var result = defs.TryWrite(buffer, version);
                if (!result.IsSuccess)
                {
                    Log(NatNetLogLevel.Error, string.Create(CultureInfo.InvariantCulture, $"model definitions cannot be encoded for NatNet {version}: {result}"));
                    return;
                }
                packet = buffer.AsSpan(0, result.BytesWritten).ToArray();
                _modelPackets[version] = packet;
            }
        }
        Reply(packet, to);
    }

    private void OnRequest(string command, SocketAddress from, NatNetVersion version)
    {
        var trimmed = command.Trim();
        var comma = trimmed.IndexOf(',', StringComparison.Ordinal);
        var name = comma < 0 ? trimmed : trimmed[..comma].Trim();
        var argument = comma < 0 ? string.Empty : trimmed[(comma + 1)..].Trim();

        if (_options.RequestHandler is { } handler)
        {
            ResponseMessage? own = null;
            try
            {
                own = handler(trimmed, UdpSockets.ToEndPoint(from));
            }
            catch (Exception e)
            {
                Log(NatNetLogLevel.Warning, "request handler failed for '" + trimmed + "': " + e.Message);
            }
            if (own is not null)
            {
                ReplyMessage(own, version, from);
                return;
            }
        }

        ResponseMessage? answer = null;
        if (Is(name, "FrameRate"))
        {
            answer = ResponseMessage.FromSingle(FrameRateHz);
        }
        else if (Is(name, "AnalogSamplesPerMocapFrame"))
        {
            answer = ResponseMessage.FromInt32(AnalogSamplesPerMocapFrame);
        }
        else if (Is(name, "CurrentMode"))
        {
            answer = ResponseMessage.FromInt32(CurrentMode);
        }
        else if (Is(name, "UnitsToMillimeters"))
        {
            answer = ResponseMessage.FromSingle(1000f);
        }
        else if (Is(name, "SubscribeToData") || Is(name, "SubscribeByID") || Is(name, "SubscribeByName"))
        {
            // Unicast subscription filters: accepted, not applied (every client receives the whole frame).
            answer = ResponseMessage.FromInt32(0);
        }
        else if (Is(name, "Bitstream"))
        {
            answer = OnBitstream(argument, from);
        }
        else if (NatNetForwardedCommands.IsMotiveChanging(name))
        {
            if (_options.AllowForwarding && _options.Forwarder is { } forwarder)
            {
                Interlocked.Increment(ref Statistics._forwardedRequests);
                _ = ForwardAsync(forwarder, trimmed, UdpSockets.Copy(from), version);
                return;
            }
            Log(NatNetLogLevel.Information, "request '" + trimmed + "' would change Motive and forwarding is off: answered UNRECOGNIZED");
        }

        if (answer is null)
        {
            Interlocked.Increment(ref Statistics._unrecognizedRequests);
            ReplyMessage(EmptyMessage.UnrecognizedRequest, version, from);
            return;
        }
        ReplyMessage(answer, version, from);
    }

    private ResponseMessage OnBitstream(string argument, SocketAddress from)
    {
        if (!NatNetVersion.TryParse(argument, out var requested) || !Acceptable(requested))
        {
            Log(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture,
                $"client {UdpSockets.ToEndPoint(from)} asked for bitstream '{argument}', which cannot be served (supported {NatNetVersion.V2_5.MajorMinor} to {NatNetVersion.Latest.MajorMinor})"));
            return ResponseMessage.FromInt32(-1);
        }
        if (!_clients.SetVersion(from, requested))
        {
            Version = requested;
        }
        lock (_stateLock)
        {
            _modelsChangedFramesLeft = ModelsChangedFrames;
        }
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture, $"client {UdpSockets.ToEndPoint(from)} now receives NatNet {requested}"));
        return ResponseMessage.FromInt32(0);
    }

    private bool Acceptable(NatNetVersion requested)
    {
        lock (_stateLock)
        {
            if (_rawModelPacket is not null)
            {
                // Replaying raw packets: only the recorded layout exists.
                return requested.MajorMinor == _version.MajorMinor;
            }
        }
        return requested.IsSupported && requested.IsAtLeast(2, 5) && requested.MajorMinor <= NatNetVersion.Latest;
    }

    private async Task ForwardAsync(NatNetRequestForwarder forwarder, string command, SocketAddress to, NatNetVersion version)
    {
        ResponseMessage? response = null;
        try
        {
            using var timeout = CancellationTokenSource.CreateLinkedTokenSource(_stopping.Token);
            timeout.CancelAfter(_options.ForwardTimeout);
            response = await forwarder(command, timeout.Token).ConfigureAwait(false);
        }
        catch (Exception e) when (e is OperationCanceledException or TimeoutException or InvalidOperationException or SocketException or ObjectDisposedException)
        {
            Log(NatNetLogLevel.Warning, "forwarding '" + command + "' upstream failed: " + e.Message);
        }
        if (_disposed)
        {
            return;
        }
        var packet = response is null ? EmptyMessage.UnrecognizedRequest.ToPacket(version) : response.ToPacket(version);
        if (response is null)
        {
            Interlocked.Increment(ref Statistics._unrecognizedRequests);
        }
        Reply(packet, to);
    }

    private ServerInfoMessage BuildServerInfo(NatNetVersion version) => new(
        new NatNetSender(_options.AppName, _appVersion, version),
        new NatNetConnectionInfo(
            _time.TimestampFrequency,
            (ushort)DataEndPoint.Port,
            (_options.Mode & NatNetStreamingMode.Multicast) != 0,
            (_options.Mode & NatNetStreamingMode.Multicast) != 0 ? _options.MulticastGroup : IPAddress.Any));

    private void Sweep()
    {
        if (_disposed)
        {
            return;
        }
        var timeout = (long)(_options.ClientTimeout.TotalSeconds * _time.TimestampFrequency);
        var dropped = _clients.RemoveSilent(_time.GetTimestamp(), timeout, OnClientTimedOut);
        if (dropped > 0)
        {
            Interlocked.Add(ref Statistics._clientsDropped, dropped);
        }
    }

    private void OnClientTimedOut(IPEndPoint client) =>
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture, $"client {client} dropped: silent for more than {_options.ClientTimeout.TotalSeconds:0.#} s"));

    private void OnHandlerError(Exception e) => Log(NatNetLogLevel.Error, "NatNet server command handling failed: " + e);

    private void Log(NatNetLogLevel level, string message) => _log?.Invoke(level, message);

    private static bool Is(string name, string expected) => string.Equals(name, expected, StringComparison.OrdinalIgnoreCase);

    private static NatNetVersion AssemblyVersion()
    {
        var v = typeof(NatNetServer).Assembly.GetName().Version ?? new Version(0, 1, 0, 0);
        return new NatNetVersion((byte)Math.Clamp(v.Major, 0, 255), (byte)Math.Clamp(v.Minor, 0, 255), (byte)Math.Clamp(v.Build, 0, 255), (byte)Math.Clamp(v.Revision, 0, 255));
    }
}
