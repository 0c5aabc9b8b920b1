using System.Globalization;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// A NatNet client. Unicast: CONNECT from the command socket, frames arrive on that same socket,
/// KEEPALIVE every second. Multicast: the group is joined on the data port, commands go unicast to the
/// server's command port. Model definitions are asked for on every (re)connection and again when a
/// frame says the tracked models changed. Echo requests keep the link alive and synchronise the
/// clocks, so every frame carries its capture time (<see cref="NatNetFrameTiming"/>). When the server
/// falls silent for <see cref="NatNetClientOptions.LostAfter"/> the client reports
/// <see cref="NatNetConnectionState.Lost"/> and keeps sending CONNECT until it answers again.
/// <para>Threading: events are raised on the client's receive thread (frames from exactly one thread:
/// the command socket in unicast, the data socket in multicast) or on its timer thread (state changes);
/// <see cref="FrameReceived"/> hands out one reused <see cref="FrameOfData"/> and allocates nothing per
/// frame. Malformed datagrams are counted in <see cref="NatNetClientStatistics.Malformed"/> and never
/// end the receive loop; exceptions thrown by handlers are caught and counted.</para>
/// </summary>
public sealed class NatNetClient : IDisposable
{
    private readonly NatNetClientOptions _options;
    private readonly TimeProvider _time;
    private readonly NatNetLogHandler? _log;
    private readonly Lock _lock = new();
    private readonly Lock _sendLock = new();
    private readonly ConnectionMonitor _monitor;
    private readonly ClockSynchronizer _clock;
    private readonly FrameOfData _frame = new();
    private readonly byte[] _sendBuffer = new byte[NatNetLimits.MaxPacketBytes];
    private readonly SocketAddress _server;
    private readonly bool _unicast;
    private readonly SemaphoreSlim _requestGate = new(1, 1);
    private readonly Queue<NatNetConnectionState> _stateEvents = new();
    private readonly Lock _eventLock = new();
    private Socket? _command;
    private Socket? _data;
    private DatagramReceiver? _commandReceiver;
    private DatagramReceiver? _dataReceiver;
    private ITimer? _timer;
    private TaskCompletionSource<NatNetRequestResult>? _pending;
    private NatNetVersion _version;
    private ServerInfoMessage? _serverInfo;
    private ModelDefinitionsMessage? _models;
    private bool _started;
    private bool _disposed;

    /// <summary>Creates a client; nothing is bound until <see cref="Start"/>.</summary>
    public NatNetClient(NatNetClientOptions options)
    {
        ArgumentNullException.ThrowIfNull(options);
        _options = options;
        _time = options.Time ?? TimeProvider.System;
        _log = options.Log;
        _unicast = options.ConnectionType == NatNetConnectionType.Unicast;
        _monitor = new ConnectionMonitor(_time.TimestampFrequency, _unicast, options.ConnectRetryInterval, options.KeepAliveInterval,
            options.EchoInterval, options.LostAfter, options.ModelDefinitionsRetryInterval);
        _clock = new ClockSynchronizer(_time.TimestampFrequency);
        _server = new IPEndPoint(options.ServerAddress, options.ServerCommandPort).Serialize();
        _version = options.AssumedVersion ?? default;
    }

    /// <summary>Raised for every decoded frame (see <see cref="NatNetFrameHandler"/> for the reuse rules).</summary>
    public event NatNetFrameHandler? FrameReceived;

    /// <summary>Raised when model definitions arrive (on the receive thread; the object is new each time and may be kept).</summary>
    public event Action<ModelDefinitionsMessage>? ModelDefinitionsReceived;

    /// <summary>Raised when SERVERINFO arrives (on the receive thread).</summary>
    public event Action<ServerInfoMessage>? ServerInfoReceived;

    /// <summary>Raised when <see cref="State"/> changes (on the receive or timer thread).</summary>
    public event Action<NatNetConnectionState>? StateChanged;

    /// <summary>Raised for every datagram from the server before decoding (raw recording).</summary>
    public event NatNetRawPacketHandler? RawPacketReceived;

    /// <summary>Raised for NAT_MESSAGESTRING text from the server.</summary>
    public event Action<string>? MessageReceived;

    /// <summary>The options the client was created with.</summary>
    public NatNetClientOptions Options => _options;

    /// <summary>Counters.</summary>
    public NatNetClientStatistics Statistics { get; } = new();

    /// <summary>The link state.</summary>
    public NatNetConnectionState State
    {
        get
        {
            lock (_lock)
            {
                return _monitor.State;
            }
        }
    }

    /// <summary>The negotiated NatNet version (0.0.0.0 before SERVERINFO unless <see cref="NatNetClientOptions.AssumedVersion"/>).</summary>
    public NatNetVersion Version
    {
        get
        {
            lock (_lock)
            {
                return _version;
            }
        }
    }

    /// <summary>The last SERVERINFO, or null.</summary>
    public ServerInfoMessage? ServerInfo
    {
        get
        {
            lock (_lock)
            {
                return _serverInfo;
            }
        }
    }

    /// <summary>The last model definitions, or null.</summary>
    public ModelDefinitionsMessage? ModelDefinitions
    {
        get
        {
            lock (_lock)
            {
                return _models;
            }
        }
    }

    /// <summary>The local endpoint of the command socket (unicast frames arrive here), after <see cref="Start"/>.</summary>
    public IPEndPoint? LocalCommandEndPoint => _command?.LocalEndPoint as IPEndPoint;

    /// <summary>True once echo pairs have synchronised the clocks.</summary>
    public bool IsClockSynchronized => _clock.IsSynchronized;

    /// <summary>Server clock minus local clock, seconds (valid when <see cref="IsClockSynchronized"/>).</summary>
    public double ClockOffsetSeconds => _clock.OffsetSeconds;

    /// <summary>Round trip of the echo pair used for the clock sync, seconds (NaN before the first).</summary>
    public double RoundTripSeconds => _clock.RoundTripSeconds;

    /// <summary>Times the link was lost since <see cref="Start"/>.</summary>
    public int LostCount
    {
        get
        {
            lock (_lock)
            {
                return _monitor.LostCount;
            }
        }
    }

    /// <summary>Times the link was (re)established since <see cref="Start"/>.</summary>
    public int ConnectCount
    {
        get
        {
            lock (_lock)
            {
                return _monitor.ConnectCount;
            }
        }
    }

    /// <summary>Binds the sockets, sends CONNECT and starts the receive threads and the timer.
    /// Throws <see cref="NatNetBindException"/> when the local address or data port cannot be used.</summary>
    public void Start()
    {
        ObjectDisposedException.ThrowIf(_disposed, this);
        if (_started)
        {
            throw new InvalidOperationException("the client is already started");
        }
        try
        {
            _command = UdpSockets.Bind(new IPEndPoint(_options.LocalAddress, 0), "NatNet client command socket", reuseAddress: false);
            if (!_unicast)
            {
                _data = UdpSockets.Bind(new IPEndPoint(IPAddress.Any, _options.DataPort), "NatNet client data socket", reuseAddress: true);
                UdpSockets.JoinMulticast(_data, _options.MulticastGroup, _options.LocalAddress, "NatNet client data socket");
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
        _commandReceiver = new DatagramReceiver(_command, "NatNet client commands", _time, OnCommandDatagram, OnHandlerError);
        _commandReceiver.Start();
        if (_data is not null)
        {
            _dataReceiver = new DatagramReceiver(_data, "NatNet client data", _time, OnDataDatagram, OnHandlerError);
            _dataReceiver.Start();
        }
        ConnectionActions actions;
        lock (_lock)
        {
            actions = _monitor.Start(_time.GetTimestamp());
            _stateEvents.Enqueue(NatNetConnectionState.Connecting);
        }
        Perform(actions);
        _timer = _time.CreateTimer(static s => ((NatNetClient)s!).Tick(), this, _options.TickInterval, _options.TickInterval);
        Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
            $"NatNet client ({_options.ConnectionType}) on {LocalCommandEndPoint} connecting to {_options.ServerAddress}:{_options.ServerCommandPort}"));
    }

    /// <summary>Sends NAT_REQUEST_MODELDEF now (the answer raises <see cref="ModelDefinitionsReceived"/>).</summary>
    public bool RequestModelDefinitions() => SendMessage(EmptyMessage.RequestModelDef);

    /// <summary>
    /// Sends a NAT_REQUEST (e.g. "FrameRate") and waits for the server's NAT_RESPONSE or
    /// NAT_UNRECOGNIZED_REQUEST, trying <paramref name="tries"/> times with <paramref name="timeout"/> each.
    /// One request is outstanding at a time (NatNet responses carry no request id); concurrent calls queue.
    /// </summary>
    public async Task<NatNetRequestResult> SendRequestAsync(string command, TimeSpan timeout, int tries = 1, CancellationToken cancellationToken = default)
    {
        ArgumentNullException.ThrowIfNull(command);
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(tries);
        if (!_started || _disposed)
        {
            return new NatNetRequestResult(NatNetRequestStatus.NotConnected, null);
        }
        await _requestGate.WaitAsync(cancellationToken).ConfigureAwait(false);
        try
        {
            var request = new RequestMessage(command);
            for (var attempt = 0; attempt < tries; attempt++)
            {
                var tcs = new TaskCompletionSource<NatNetRequestResult>(TaskCreationOptions.RunContinuationsAsynchronously);
                lock (_lock)
                {
                    _pending = tcs;
                }
                if (!SendMessage(request))
                {
                    continue;
                }
                try
                {
                    var result = await tcs.Task.WaitAsync(timeout, _time, cancellationToken).ConfigureAwait(false);
                    FollowBitstream(command, result);
                    return result;
                }
                catch (TimeoutException)
                {
                }
                finally
                {
                    lock (_lock)
                    {
                        if (_pending == tcs)
                        {
                            _pending = null;
                        }
                    }
                }
            }
            Interlocked.Increment(ref Statistics._requestsTimedOut);
            return new NatNetRequestResult(NatNetRequestStatus.TimedOut, null);
        }
        finally
        {
            _requestGate.Release();
        }
    }

    /// <summary>Sends DISCONNECT, stops the threads and closes the sockets.</summary>
    public void Dispose()
    {
        if (_disposed)
        {
            return;
        }
        if (_started)
        {
            SendMessage(EmptyMessage.Disconnect);
        }
        _disposed = true;
        _timer?.Dispose();
        _commandReceiver?.Dispose();
        _dataReceiver?.Dispose();
        TaskCompletionSource<NatNetRequestResult>? pending;
        lock (_lock)
        {
            _monitor.Stop();
            pending = _pending;
            _pending = null;
            if (_started)
            {
                _stateEvents.Enqueue(NatNetConnectionState.Stopped);
            }
        }
        pending?.TrySetResult(new NatNetRequestResult(NatNetRequestStatus.NotConnected, null));
        lock (_sendLock)
        {
            _command?.Dispose();
            _data?.Dispose();
        }
        _requestGate.Dispose();
        DrainStateEvents();
    }

    /// <summary>After an accepted "Bitstream,x.y" request the server streams that layout: decode it from now on.</summary>
    private void FollowBitstream(string command, NatNetRequestResult result)
    {
        if (result.Status != NatNetRequestStatus.Answered || result.Response is not { Kind: NatNetResponseKind.Value, Value: 0 })
        {
            return;
        }
        var trimmed = command.Trim();
        if (!trimmed.StartsWith("Bitstream,", StringComparison.OrdinalIgnoreCase)
            || !NatNetVersion.TryParse(trimmed["Bitstream,".Length..].Trim(), out var version) || !version.IsSupported)
        {
            return;
        }
        lock (_lock)
        {
            _version = version;
        }
        Log(NatNetLogLevel.Information, "decoding NatNet " + version + " as asked by a Bitstream request");
    }

    private void Tick()
    {
        if (_disposed)
        {
            return;
        }
        ConnectionActions actions;
        lock (_lock)
        {
            actions = Track(_monitor.Tick(_time.GetTimestamp()));
        }
        if (actions != ConnectionActions.None)
        {
            Perform(actions);
        }
    }

    private void Perform(ConnectionActions actions)
    {
        if ((actions & ConnectionActions.ReportLost) != 0)
        {
            Log(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture,
                $"NatNet server {_options.ServerAddress}:{_options.ServerCommandPort} silent for {_options.LostAfter.TotalSeconds:0.0#} s: connection lost, retrying"));
        }
        if ((actions & ConnectionActions.SendConnect) != 0)
        {
            var sender = new NatNetSender(_options.AppName, new NatNetVersion(0, 1), NatNetVersion.Latest);
            SendMessage(new ConnectMessage(sender, new NatNetConnectOptions(false, _options.RequestedVersion ?? default)), NatNetVersion.Latest);
        }
        if ((actions & ConnectionActions.RequestModelDefinitions) != 0)
        {
            SendMessage(EmptyMessage.RequestModelDef);
        }
        if ((actions & ConnectionActions.SendKeepAlive) != 0)
        {
            SendMessage(EmptyMessage.KeepAlive);
        }
        if ((actions & ConnectionActions.SendEcho) != 0)
        {
            SendMessage(new EchoRequestMessage(_time.GetTimestamp()));
        }
        if ((actions & (ConnectionActions.ReportLost | ConnectionActions.ReportConnected)) != 0 || _stateEvents.Count > 0)
        {
            DrainStateEvents();
        }
    }

    private bool SendMessage<TMessage>(in TMessage message, NatNetVersion? version = null)
        where TMessage : INatNetMessage
    {
        var socket = _command;
        if (socket is null)
        {
            return false;
        }
        var v = version ?? Version;
        if (v.IsUnknown)
        {
            v = NatNetVersion.Latest;
        }
        lock (_sendLock)
        {
            if (_disposed)
            {
                return false;
            }
            var result = message.TryWrite(_sendBuffer, v);
            if (!result.IsSuccess)
            {
                return false;
            }
            try
            {
                socket.SendTo(_sendBuffer.AsSpan(0, result.BytesWritten), SocketFlags.None, _server);
                return true;
            }
            catch (SocketException)
            {
                Interlocked.Increment(ref Statistics._sendErrors);
                return false;
            }
            catch (ObjectDisposedException)
            {
                return false;
            }
        }
    }

    private void OnCommandDatagram(ReadOnlySpan<byte> datagram, SocketAddress from, long timestamp)
    {
        if (!SameAddress(from, _server))
        {
            Interlocked.Increment(ref Statistics._foreignPackets);
            return;
        }
        Handle(datagram, timestamp, framesAllowed: _unicast);
    }

    private void OnDataDatagram(ReadOnlySpan<byte> datagram, SocketAddress from, long timestamp) =>
        Handle(datagram, timestamp, framesAllowed: true);

    private void Handle(ReadOnlySpan<byte> datagram, long timestamp, bool framesAllowed)
    {
        Interlocked.Increment(ref Statistics._packets);
        RawPacketReceived?.Invoke(datagram, timestamp);
        var header = NatNetPacket.TryRead(datagram, out var packet);
        if (!header.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetPacket.Identify(datagram) ?? (NatNetMessageId)ushort.MaxValue, header);
            return;
        }
        switch (packet.MessageId)
        {
            case NatNetMessageId.FrameOfData:
                if (framesAllowed)
                {
                    OnFrame(packet.Payload, timestamp);
                }
                break;
            case NatNetMessageId.ServerInfo:
                OnServerInfo(packet.Payload, timestamp);
                break;
            case NatNetMessageId.ModelDef:
                OnModelDefinitions(packet.Payload, timestamp);
                break;
            case NatNetMessageId.EchoResponse:
                {
                    var r = EchoResponseMessage.TryRead(packet.Payload, Version, out var echo, out _);
                    if (!r.IsSuccess)
                    {
                        Statistics.Malformed.Count(packet.MessageId, r);
                        return;
                    }
                    Heard(timestamp);
                    if (echo.RequestTimestamp <= timestamp && _clock.AddSample(echo.RequestTimestamp, echo.ServerTimestamp, timestamp))
                    {
                        Interlocked.Increment(ref Statistics._echoSamples);
                    }
                    break;
                }
            case NatNetMessageId.Response:
                {
                    ResponseMessage.TryRead(packet.Payload, Version, out var response, out _);
                    Heard(timestamp);
                    CompletePending(new NatNetRequestResult(NatNetRequestStatus.Answered, response));
                    break;
                }
            case NatNetMessageId.UnrecognizedRequest:
                Heard(timestamp);
                CompletePending(new NatNetRequestResult(NatNetRequestStatus.Unrecognized, null));
                break;
            case NatNetMessageId.MessageString:
                {
                    MessageStringMessage.TryRead(packet.Payload, Version, out var message, out _);
                    Heard(timestamp);
                    MessageReceived?.Invoke(message.Text);
                    break;
                }
            case NatNetMessageId.DisconnectByTimeout:
            case NatNetMessageId.Disconnect:
                Heard(timestamp);
                Log(NatNetLogLevel.Warning, "the NatNet server disconnected this client; reconnecting");
                Perform(ConnectionActions.SendConnect);
                break;
            case NatNetMessageId.Connect:
            case NatNetMessageId.Request:
            case NatNetMessageId.RequestModelDef:
            case NatNetMessageId.RequestFrameOfData:
            case NatNetMessageId.KeepAlive:
            case NatNetMessageId.EchoRequest:
            case NatNetMessageId.Discovery:
                // Client-to-server messages (another client's multicast chatter): ignored.
                break;
            default:
                Statistics.Malformed.Count(packet.MessageId, NatNetReadResult.Fail(NatNetReadStatus.WrongMessageId, "Packet.MessageId", 0));
                break;
        }
    }

    private void OnFrame(ReadOnlySpan<byte> payload, long timestamp)
    {
        NatNetVersion version;
        lock (_lock)
        {
            version = _version;
        }
        if (version.IsUnknown)
        {
            Interlocked.Increment(ref Statistics._framesWithoutVersion);
            return;
        }
        var result = FrameOfData.TryRead(payload, version, _frame, out _);
        if (!result.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetMessageId.FrameOfData, result);
            return;
        }
        ConnectionActions actions;
        NatNetConnectionState before;
        lock (_lock)
        {
            before = _monitor.State;
            actions = Track(_monitor.OnFrame(timestamp, (_frame.Params & FrameParams.TrackedModelsChanged) != 0));
        }
        if (actions != ConnectionActions.None)
        {
            if (before == NatNetConnectionState.Lost)
            {
                _clock.Reset();
                Log(NatNetLogLevel.Information, "NatNet server frames are back: connection resumed");
            }
            Perform(actions);
        }
        _clock.TryServerToLocal((ulong)_frame.CameraMidExposureTimestamp, out var capture);
        _clock.TryServerToLocal((ulong)_frame.TransmitTimestamp, out var transmit);
        var timing = new NatNetFrameTiming(timestamp, capture, transmit, _time.TimestampFrequency);
        Interlocked.Increment(ref Statistics._frames);
        var handler = FrameReceived;
        if (handler is not null)
        {
            try
            {
                handler(_frame, in timing);
            }
            catch (Exception e)
            {
                OnHandlerError(e);
            }
        }
    }

    private void OnServerInfo(ReadOnlySpan<byte> payload, long timestamp)
    {
        var r = ServerInfoMessage.TryRead(payload, Version, out var info, out _);
        if (!r.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetMessageId.ServerInfo, r);
            return;
        }
        Interlocked.Increment(ref Statistics._serverInfos);
        var negotiated = info.Sender.NatNetVersion;
        if (_options.RequestedVersion is { } requested && negotiated.IsAtLeast(4, 0) && requested.IsSupported)
        {
            negotiated = requested;
        }
        ConnectionActions actions;
        bool resumed;
        lock (_lock)
        {
            resumed = _monitor.State == NatNetConnectionState.Lost;
            _serverInfo = info;
            if (negotiated.IsSupported)
            {
                _version = negotiated;
            }
            actions = Track(_monitor.OnServerInfo(timestamp));
        }
        if (resumed)
        {
            _clock.Reset();
        }
        _clock.SetServerFrequency(info.ConnectionInfo?.HighResClockFrequency ?? 0);
        if ((actions & ConnectionActions.ReportConnected) != 0)
        {
            Log(NatNetLogLevel.Information, string.Create(CultureInfo.InvariantCulture,
                $"{(resumed ? "reconnected to" : "connected to")} {info.Sender.AppName} {info.Sender.AppVersion} (NatNet {info.Sender.NatNetVersion}, decoding {negotiated})"));
        }
        ServerInfoReceived?.Invoke(info);
        Perform(actions);
    }

    private void OnModelDefinitions(ReadOnlySpan<byte> payload, long timestamp)
    {
        var version = Version;
        if (version.IsUnknown)
        {
            return;
        }
        var r = ModelDefinitionsMessage.TryRead(payload, version, out var defs, out _);
        if (!r.IsSuccess)
        {
            Statistics.Malformed.Count(NatNetMessageId.ModelDef, r);
            return;
        }
        Interlocked.Increment(ref Statistics._modelDefinitions);
        lock (_lock)
        {
            _models = defs;
            _monitor.OnModelDefinitions(timestamp);
        }
        ModelDefinitionsReceived?.Invoke(defs);
    }

    private void Heard(long timestamp)
    {
        lock (_lock)
        {
            _monitor.OnPacket(timestamp);
        }
    }

    private void CompletePending(NatNetRequestResult result)
    {
        TaskCompletionSource<NatNetRequestResult>? pending;
        lock (_lock)
        {
            pending = _pending;
            _pending = null;
        }
        pending?.TrySetResult(result);
    }

    /// <summary>Queues the state events of <paramref name="actions"/> (called under <c>_lock</c>, so the queue has transition order).</summary>
    private ConnectionActions Track(ConnectionActions actions)
    {
        if ((actions & ConnectionActions.ReportLost) != 0)
        {
            _stateEvents.Enqueue(NatNetConnectionState.Lost);
        }
        if ((actions & ConnectionActions.ReportConnected) != 0)
        {
            _stateEvents.Enqueue(NatNetConnectionState.Connected);
        }
        return actions;
    }

    /// <summary>Raises queued state events in transition order, one thread at a time.</summary>
    private void DrainStateEvents()
    {
        lock (_eventLock)
        {
            while (true)
            {
                NatNetConnectionState state;
                lock (_lock)
                {
                    if (!_stateEvents.TryDequeue(out state))
                    {
                        return;
                    }
                }
                RaiseState(state);
            }
        }
    }

    private void RaiseState(NatNetConnectionState state)
    {
        try
        {
            StateChanged?.Invoke(state);
        }
        catch (Exception e)
        {
            OnHandlerError(e);
        }
    }

    private void OnHandlerError(Exception e)
    {
        Interlocked.Increment(ref Statistics._handlerErrors);
        Log(NatNetLogLevel.Error, "NatNet client event handler failed: " + e.Message);
    }

    private void Log(NatNetLogLevel level, string message) => _log?.Invoke(level, message);

    /// <summary>True when both addresses have the same IP (ports ignored); no allocation.</summary>
    internal static bool SameAddress(SocketAddress a, SocketAddress b)
    {
        if (a.Family != b.Family)
        {
            return false;
        }
        var sa = a.Buffer.Span;
        var sb = b.Buffer.Span;
        return a.Family switch
        {
            AddressFamily.InterNetwork => a.Size >= 8 && b.Size >= 8 && sa.Slice(4, 4).SequenceEqual(sb.Slice(4, 4)),
            AddressFamily.InterNetworkV6 => a.Size >= 24 && b.Size >= 24 && sa.Slice(8, 16).SequenceEqual(sb.Slice(8, 16)),
            _ => a.Equals(b),
        };
    }
}
