using System.Buffers.Binary;
using System.Net;
using System.Text;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Client;

namespace NatNetML;

/// <summary>
/// A NatNet client with the NatNetML API, written from the protocol over MarkerRepair.NatNet: connect to a
/// server (Motive, <c>markerrepair serve</c> or <c>live</c>), read its description and model definitions,
/// receive frames through <see cref="OnFrameReady"/>, send requests.
/// <para>Threading: every method may be called from any thread (one lock). <see cref="OnFrameReady"/> is
/// raised on the client's receive thread with one reused <see cref="FrameOfMocapData"/>; do not call
/// <see cref="SendMessageAndWait(string, out byte[], out int)"/> or <see cref="GetDataDescriptions"/> from that
/// handler (their answers arrive on that same thread). Positions are metres, Motive axes (Y-up).</para>
/// </summary>
public sealed class NatNetClientML : IDisposable
{
    private readonly Lock _lock = new();
    private readonly FrameOfMocapData _frame = new();
    private NatNetClient? _client;
    private FrameOfMocapData? _last;
    private int _modelDefinitionCount;

    /// <summary>Creates a disconnected client.</summary>
    public NatNetClientML()
    {
    }

    /// <summary>Raised for every frame, on the receive thread.</summary>
    public event FrameReadyEventHandler? OnFrameReady;

    /// <summary>How long <see cref="Connect"/> waits for the server's SERVERINFO, milliseconds.</summary>
    public int ConnectTimeoutMilliseconds { get; set; } = 3000;

    /// <summary>Connects: opens the sockets, sends CONNECT and waits for SERVERINFO. Returns 0 (<see cref="ErrorCode.OK"/>)
    /// when the server answered, <see cref="ErrorCode.Network"/> when it did not or a socket could not be opened,
    /// <see cref="ErrorCode.InvalidArgument"/> for an address that does not parse.</summary>
    public int Connect(ConnectParams connectParams)
    {
        ArgumentNullException.ThrowIfNull(connectParams);
        if (!TryParseAddress(connectParams.ServerAddress, IPAddress.Loopback, out var server)
            || !TryParseAddress(connectParams.LocalAddress, IPAddress.Any, out var local)
            || !TryParseAddress(connectParams.MulticastAddress, IPAddress.Parse("239.255.42.99"), out var group))
        {
            return (int)ErrorCode.InvalidArgument;
        }
        Disconnect();
        var options = new NatNetClientOptions
        {
            ServerAddress = server,
            ServerCommandPort = connectParams.ServerCommandPort == 0 ? 1510 : connectParams.ServerCommandPort,
            LocalAddress = local,
            ConnectionType = connectParams.ConnectionType == ConnectionType.Multicast ? NatNetConnectionType.Multicast : NatNetConnectionType.Unicast,
            DataPort = connectParams.ServerDataPort == 0 ? 1511 : connectParams.ServerDataPort,
            MulticastGroup = group,
            AppName = "NatNetML",
        };
        var client = new NatNetClient(options);
        using var connected = new ManualResetEventSlim(false);
        void OnServerInfo(ServerInfoMessage info) => connected.Set();
        client.ServerInfoReceived += OnServerInfo;
        client.FrameReceived += OnFrame;
        client.ModelDefinitionsReceived += OnModelDefinitions;
        try
        {
            client.Start();
        }
        catch (NatNetBindException)
        {
            client.Dispose();
            return (int)ErrorCode.Network;
        }
        var answered = connected.Wait(ConnectTimeoutMilliseconds);
        client.ServerInfoReceived -= OnServerInfo;
        if (!answered)
        {
            client.Dispose();
            return (int)ErrorCode.Network;
        }
        lock (_lock)
        {
            _client = client;
        }
        return (int)ErrorCode.OK;
    }

    /// <summary>Sends DISCONNECT and closes the sockets. Returns 0.</summary>
    public int Disconnect()
    {
        NatNetClient? client;
        lock (_lock)
        {
            client = _client;
            _client = null;
        }
        if (client is not null)
        {
            client.FrameReceived -= OnFrame;
            client.ModelDefinitionsReceived -= OnModelDefinitions;
            client.Dispose();
        }
        return (int)ErrorCode.OK;
    }

    /// <summary>Fills <paramref name="serverDescription"/> from the server's SERVERINFO. Returns 0, or
    /// <see cref="ErrorCode.InvalidOperation"/> when not connected (HostPresent is then false).</summary>
    public int GetServerDescription(ServerDescription serverDescription)
    {
        ArgumentNullException.ThrowIfNull(serverDescription);
        var client = Current();
        var info = client?.ServerInfo;
        serverDescription.HostPresent = info is not null;
        if (client is null || info is null)
        {
            return (int)ErrorCode.InvalidOperation;
        }
        serverDescription.HostApp = info.Sender.AppName;
        serverDescription.HostAppVersion = VersionBytes(info.Sender.AppVersion);
        serverDescription.NatNetVersion = VersionBytes(info.Sender.NatNetVersion);
        var address = client.Options.ServerAddress;
        serverDescription.HostComputerAddress = address.GetAddressBytes();
        serverDescription.HostComputerName = address.ToString();
        if (info.ConnectionInfo is { } c)
        {
            serverDescription.bConnectionInfoValid = true;
            serverDescription.HighResClockFrequency = (ulong)Math.Max(0, c.HighResClockFrequency);
            serverDescription.ConnectionDataPort = c.DataPort;
            serverDescription.ConnectionMulticast = c.IsMulticast;
            serverDescription.ConnectionMulticastAddress = c.MulticastGroup.GetAddressBytes();
        }
        else
        {
            serverDescription.bConnectionInfoValid = false;
        }
        return (int)ErrorCode.OK;
    }

    /// <summary>Asks the server for its model definitions and waits up to a second for them; false when none
    /// arrived and none were known (the list is then empty).</summary>
    public bool GetDataDescriptions(out List<DataDescriptor> dataDescriptions)
    {
        dataDescriptions = [];
        var client = Current();
        if (client is null)
        {
            return false;
        }
        var before = Volatile.Read(ref _modelDefinitionCount);
        client.RequestModelDefinitions();
        var deadline = Environment.TickCount64 + 1000;
        while (Volatile.Read(ref _modelDefinitionCount) == before && Environment.TickCount64 < deadline)
        {
            Thread.Sleep(5);
        }
        var defs = client.ModelDefinitions;
        if (defs is null)
        {
            return false;
        }
        dataDescriptions = DescriptionConverter.Convert(defs);
        return true;
    }

    /// <summary>A copy of the latest frame (may be kept), or null before the first.</summary>
    public FrameOfMocapData? GetLastFrameOfData()
    {
        lock (_lock)
        {
            return _last is null ? null : FrameConverter.Copy(_last);
        }
    }

    /// <summary>Sends a request (e.g. "FrameRate") and waits: 10 tries of 100 ms. See the overload.</summary>
    public int SendMessageAndWait(string request, out byte[] response, out int responseSize) =>
        SendMessageAndWait(request, 10, 100, out response, out responseSize);

    /// <summary>
    /// Sends a request and waits for the answer, <paramref name="tries"/> times <paramref name="timeout"/> milliseconds.
    /// Returns 0 with the response bytes (a 4-byte little-endian int or float, or a NUL-terminated string);
    /// <see cref="ErrorCode.External"/> when the server did not recognise it; <see cref="ErrorCode.Network"/> on
    /// timeout; <see cref="ErrorCode.InvalidOperation"/> when not connected.
    /// </summary>
    public int SendMessageAndWait(string request, int tries, int timeout, out byte[] response, out int responseSize)
    {
        ArgumentNullException.ThrowIfNull(request);
        response = [];
        responseSize = 0;
        var client = Current();
        if (client is null)
        {
            return (int)ErrorCode.InvalidOperation;
        }
        var result = client.SendRequestAsync(request, TimeSpan.FromMilliseconds(Math.Max(1, timeout)), Math.Max(1, tries)).GetAwaiter().GetResult();
        switch (result.Status)
        {
            case NatNetRequestStatus.Answered:
                var r = result.Response!;
                if (r.Kind == NatNetResponseKind.Value)
                {
                    response = new byte[4];
                    BinaryPrimitives.WriteInt32LittleEndian(response, r.Value);
                }
                else
                {
                    response = new byte[Encoding.UTF8.GetByteCount(r.Text) + 1];
                    Encoding.UTF8.GetBytes(r.Text, response);
                }
                responseSize = response.Length;
                return (int)ErrorCode.OK;
            case NatNetRequestStatus.Unrecognized:
                return (int)ErrorCode.External;
            case NatNetRequestStatus.NotConnected:
                return (int)ErrorCode.InvalidOperation;
            default:
                return (int)ErrorCode.Network;
        }
    }

    /// <summary>The NatNet version this library speaks: major, minor, build, revision.</summary>
    [System.Diagnostics.CodeAnalysis.SuppressMessage("Performance", "CA1822:Mark members as static", Justification = "An instance method in the NatNetML API clients are written against.")]
    public int[] NatNetVersion()
    {
        var v = MarkerRepair.NatNet.Protocol.NatNetVersion.Latest;
        return [v.Major, v.Minor, v.Build, v.Revision];
    }

    /// <summary>Seconds from a server clock stamp (e.g. <see cref="FrameOfMocapData.CameraMidExposureTimestamp"/>) to now,
    /// through the echo clock sync; NaN when the clocks are not synchronised yet.</summary>
    public double SecondsSinceHostTimestamp(ulong hostTimestamp)
    {
        var client = Current();
        var frequency = client?.ServerInfo?.ConnectionInfo?.HighResClockFrequency ?? 0;
        if (client is null || frequency <= 0 || !client.IsClockSynchronized)
        {
            return double.NaN;
        }
        var time = client.Options.Time ?? TimeProvider.System;
        var nowLocal = (double)time.GetTimestamp() / time.TimestampFrequency;
        var stampLocal = (double)hostTimestamp / frequency - client.ClockOffsetSeconds;
        return nowLocal - stampLocal;
    }

    /// <summary>Same as <see cref="Disconnect"/>.</summary>
    public void Dispose() => Disconnect();

    private NatNetClient? Current()
    {
        lock (_lock)
        {
            return _client;
        }
    }

    private void OnFrame(FrameOfData frame, in NatNetFrameTiming timing)
    {
        lock (_lock)
        {
            FrameConverter.Fill(frame, _frame);
            _last = _frame;
        }
        OnFrameReady?.Invoke(_frame, this);
    }

    private void OnModelDefinitions(ModelDefinitionsMessage definitions) => Interlocked.Increment(ref _modelDefinitionCount);

    private static byte[] VersionBytes(MarkerRepair.NatNet.Protocol.NatNetVersion v) => [v.Major, v.Minor, v.Build, v.Revision];

    private static bool TryParseAddress(string? text, IPAddress fallback, out IPAddress address)
    {
        if (string.IsNullOrWhiteSpace(text))
        {
            address = fallback;
            return true;
        }
        if (string.Equals(text.Trim(), "localhost", StringComparison.OrdinalIgnoreCase))
        {
            address = IPAddress.Loopback;
            return true;
        }
        return IPAddress.TryParse(text.Trim(), out address!);
    }

    /// <summary>Where and how to connect (see <see cref="Connect"/>).</summary>
    public sealed class ConnectParams
    {
        /// <summary>Unicast or multicast.</summary>
        public ConnectionType ConnectionType { get; set; } = ConnectionType.Multicast;

        /// <summary>The server's IPv4 address ("127.0.0.1"); empty: loopback.</summary>
        public string ServerAddress { get; set; } = string.Empty;

        /// <summary>The local address (and multicast interface); empty: any.</summary>
        public string LocalAddress { get; set; } = string.Empty;

        /// <summary>The server's command port (0: 1510).</summary>
        public ushort ServerCommandPort { get; set; } = 1510;

        /// <summary>The data port (multicast listen port; 0: 1511).</summary>
        public ushort ServerDataPort { get; set; } = 1511;

        /// <summary>The multicast group; empty: 239.255.42.99.</summary>
        public string MulticastAddress { get; set; } = string.Empty;
    }
}
