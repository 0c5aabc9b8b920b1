using System.Collections.Concurrent;
using System.Net;
using System.Net.Sockets;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Client;
using MarkerRepair.NatNet.Transport.Server;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Transport;

[Collection(LoopbackTestGroup.Name)]
public sealed class ClientServerLoopbackTests
{
    // Only ever waited on for something that must happen (it returns as soon as it does): generous, for a loaded CI machine.
    private static readonly TimeSpan Patience = TimeSpan.FromSeconds(10);

    [Fact]
    public void Unicast_ConnectServerInfoModelDefinitionsAndFrames_ArriveIntact()
    {
        using var server = Loopback.Server();
        server.SetModelDefinitions(TestFrames.Definitions());
        using var pump = new FramePump(server);
        using var client = Loopback.Client(server);
        ServerInfoMessage? info = null;
        ModelDefinitionsMessage? defs = null;
        var frames = 0;
        var mismatches = 0;
        var withCaptureTime = 0;
        var expected = new FrameOfData();
        client.ServerInfoReceived += i => info = i;
        client.ModelDefinitionsReceived += d => defs = d;
        client.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) =>
        {
            TestFrames.Fill(expected, f.FrameNumber);
            if (!f.LabeledMarkers.AsSpan().SequenceEqual(expected.LabeledMarkers.AsSpan())
                || !f.MarkerSetMarkers.AsSpan().SequenceEqual(expected.MarkerSetMarkers.AsSpan())
                || f.RigidBodies[0] != expected.RigidBodies[0] || f.MarkerSets[0].Name != "Derrick")
            {
                mismatches++;
            }
            if (t.HasCaptureTime && t.CaptureToReceiveMilliseconds is > 3 and < 100)
            {
                withCaptureTime++;
            }
            frames++;
        };
        client.Start();
        Wait.For(() => frames >= 100 && defs is not null && withCaptureTime > 0, Patience, "100 frames, model definitions, clock sync");
        Assert.Equal(NatNetConnectionState.Connected, client.State);
        Assert.Equal("MarkerRepair", info!.Sender.AppName);
        Assert.Equal(NatNetVersion.V4_1, info.Sender.NatNetVersion);
        Assert.Equal(server.DataEndPoint.Port, info.ConnectionInfo!.Value.DataPort);
        Assert.Equal(NatNetVersion.V4_1, client.Version);
        Assert.Equal("Derrick", Assert.IsType<MarkerSetDescription>(defs!.Descriptions[0]).Name);
        Assert.Equal(0, mismatches);
        Assert.Equal(0, client.Statistics.Malformed.Total);
        var registered = Assert.Single(server.Clients);
        Assert.Equal(client.LocalCommandEndPoint, registered.EndPoint);
        Assert.True(client.RoundTripSeconds < 0.05, $"loopback round trip {client.RoundTripSeconds * 1000:0.0} ms");
    }

    [Fact]
    public void VendorStyleClient_GetsServerInfoFromCommandPort_AndFramesOnItsConnectSocketFromDataPort()
    {
        using var server = Loopback.Server();
        using var pump = new FramePump(server);
        using var socket = Loopback.RawSocket();
        Loopback.Send(socket, Loopback.VendorConnect(), server.CommandEndPoint);
        var (info, infoFrom) = Loopback.Receive(socket, NatNetMessageId.ServerInfo, Patience);
        Assert.Equal(server.CommandEndPoint.Port, infoFrom.Port);
        Assert.Equal(4 + NatNetLimits.SenderBytes + NatNetLimits.ConnectionInfoBytes, info.Length);
        var (frame, frameFrom) = Loopback.Receive(socket, NatNetMessageId.FrameOfData, Patience);
        Assert.Equal(server.DataEndPoint.Port, frameFrom.Port);
        Assert.True(NatNetPacket.TryRead(frame, out var packet).IsSuccess);
        var decoded = new FrameOfData();
        Assert.True(FrameOfData.TryRead(packet.Payload, NatNetVersion.V4_1, decoded, out var consumed).IsSuccess);
        Assert.Equal(packet.Payload.Length, consumed);
        Assert.Equal(3, decoded.LabeledMarkers.Count);
    }

    [Fact]
    public void BitstreamRequest_FromOneClient_ChangesOnlyItsLayout()
    {
        using var server = Loopback.Server();
        server.SetModelDefinitions(TestFrames.Definitions());
        using var pump = new FramePump(server);
        using var old = Loopback.RawSocket();
        using var modern = Loopback.RawSocket();
        Loopback.Send(old, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Send(modern, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Receive(old, NatNetMessageId.ServerInfo, Patience);
        Loopback.Receive(modern, NatNetMessageId.ServerInfo, Patience);
        Loopback.Send(old, new RequestMessage("Bitstream,3.0"), server.CommandEndPoint);
        var (answer, _) = Loopback.Receive(old, NatNetMessageId.Response, Patience);
        Assert.True(NatNetPacket.TryRead(answer, out var r).IsSuccess);
        ResponseMessage.TryRead(r.Payload, default, out var response, out _);
        Assert.Equal(0, response.Value);

        Assert.True(DecodesAs(old, NatNetVersion.V3_0, out var oldFrame), "3.0 client frame");
        Assert.True(DecodesAs(modern, NatNetVersion.V4_1, out _), "4.1 client frame");
        Assert.Equal(3, oldFrame.LabeledMarkers.Count);

        Loopback.Send(old, EmptyMessage.RequestModelDef, server.CommandEndPoint);
        var (model, _) = Loopback.Receive(old, NatNetMessageId.ModelDef, Patience);
        Assert.True(NatNetPacket.TryRead(model, out var m).IsSuccess);
        Assert.True(ModelDefinitionsMessage.TryRead(m.Payload, NatNetVersion.V3_0, out var defs, out var used).IsSuccess);
        Assert.Equal(m.Payload.Length, used);
        Assert.Equal(2, defs.Descriptions.Count);

        Loopback.Send(old, new RequestMessage("Bitstream,9.9"), server.CommandEndPoint);
        (answer, _) = Loopback.Receive(old, NatNetMessageId.Response, Patience);
        NatNetPacket.TryRead(answer, out r);
        ResponseMessage.TryRead(r.Payload, default, out response, out _);
        Assert.Equal(-1, response.Value);
    }

    private static bool DecodesAs(Socket socket, NatNetVersion version, out FrameOfData frame)
    {
        frame = new FrameOfData();
        // Skip frames encoded before the change reached the send loop.
        for (var i = 0; i < 20; i++)
        {
            var (packet, _) = Loopback.Receive(socket, NatNetMessageId.FrameOfData, Patience);
            NatNetPacket.TryRead(packet, out var p);
            if (FrameOfData.TryRead(p.Payload, version, frame, out var consumed).IsSuccess && consumed == p.Payload.Length)
            {
                return true;
            }
        }
        return false;
    }

    [Fact]
    public async Task Requests_AreAnswered_UnknownOnesWithUnrecognized()
    {
        using var server = Loopback.Server();
        server.FrameRateHz = 240;
        server.AnalogSamplesPerMocapFrame = 3;
        using var client = Loopback.Client(server);
        client.Start();
        Wait.For(() => client.State == NatNetConnectionState.Connected, Patience, "connected");
        var timeout = TimeSpan.FromSeconds(1);

        var rate = await client.SendRequestAsync("FrameRate", timeout);
        Assert.Equal(NatNetRequestStatus.Answered, rate.Status);
        Assert.Equal(240f, rate.Response!.ValueAsSingle);
        var analog = await client.SendRequestAsync("AnalogSamplesPerMocapFrame", timeout);
        Assert.Equal(3, analog.Response!.Value);
        var mode = await client.SendRequestAsync("CurrentMode", timeout);
        Assert.Equal(0, mode.Response!.Value);
        var units = await client.SendRequestAsync("UnitsToMillimeters", timeout);
        Assert.Equal(1000f, units.Response!.ValueAsSingle);
        Assert.Equal(NatNetRequestStatus.Unrecognized, (await client.SendRequestAsync("TestRequest", timeout)).Status);
        Assert.Equal(NatNetRequestStatus.Unrecognized, (await client.SendRequestAsync("StartRecording", timeout)).Status);
        Assert.Equal(2, server.Statistics.UnrecognizedRequests);

        // On the wire: the reply to an unknown request is message id 100 with no payload.
        using var raw = Loopback.RawSocket();
        Loopback.Send(raw, new RequestMessage("NoSuchRequest"), server.CommandEndPoint);
        var (packet, _) = Loopback.Receive(raw, NatNetMessageId.UnrecognizedRequest, Patience);
        Assert.Equal(new byte[] { 100, 0, 0, 0 }, packet);
    }

    [Fact]
    public void KeepAlive_KeepsAClient_WhileASilentOneIsDropped()
    {
        // Timeouts far above the keep-alive interval and a long wait for the drop: on a loaded CI machine (four test
        // assemblies on two cores) the server's sweep timer and the client's keep-alive can both run late.
        using var server = Loopback.Server(clientTimeout: TimeSpan.FromMilliseconds(1500));
        using var client = Loopback.Client(server, o => o with { KeepAliveInterval = TimeSpan.FromMilliseconds(200) });
        client.Start();
        using var silent = Loopback.RawSocket();
        Loopback.Send(silent, Loopback.VendorConnect(), server.CommandEndPoint);
        Wait.For(() => server.ClientCount == 2, Patience, "two clients registered");
        var silentEndPoint = (IPEndPoint)silent.LocalEndPoint!;
        Wait.For(() => server.Statistics.ClientsDropped == 1, TimeSpan.FromSeconds(20), "the silent client dropped");
        Thread.Sleep(1600);
        var remaining = Assert.Single(server.Clients);
        Assert.Equal(client.LocalCommandEndPoint, remaining.EndPoint);
        Assert.NotEqual(silentEndPoint, remaining.EndPoint);
        Assert.Equal(1, server.Statistics.ClientsDropped);

        // A KEEPALIVE alone also registers (vendor clients refresh by KEEPALIVE).
        Loopback.Send(silent, EmptyMessage.KeepAlive, server.CommandEndPoint);
        Wait.For(() => server.ClientCount == 2, Patience, "re-registered by KEEPALIVE");
    }

    [Fact]
    public void DefinitionsSetAfterAClientConnected_ReachIt()
    {
        // A relay's server listens before its upstream has sent any definitions: a client that connects then is answered
        // with empty ones. Setting the definitions flags "tracked models changed" in the next frames, and the client asks
        // again.
        using var server = Loopback.Server();
        using var pump = new FramePump(server);
        using var client = Loopback.Client(server);
        client.Start();
        Wait.For(() => client.Statistics.ModelDefinitions >= 1 && client.ModelDefinitions is not null, Patience, "the first, empty definitions");
        Assert.Empty(client.ModelDefinitions!.Descriptions);
        server.SetModelDefinitions(TestFrames.Definitions("Late"));
        Wait.For(() => client.ModelDefinitions is { Descriptions.Count: > 0 }, Patience, "the definitions set later");
        Assert.Equal("Late", ((MarkerSetDescription)client.ModelDefinitions!.Descriptions[0]).Name);
    }

    [Fact]
    public void RestartedUpstream_IsNoticedWithin2s_AndPickedUpAgainWithin2s()
    {
        var first = Loopback.Server();
        var commandPort = first.CommandEndPoint.Port;
        var dataPort = first.DataEndPoint.Port;
        first.SetModelDefinitions(TestFrames.Definitions());
        using var pump = new FramePump(first);
        using var client = Loopback.Client(first);
        var frames = 0;
        var states = new ConcurrentQueue<NatNetConnectionState>();
        client.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) => Interlocked.Increment(ref frames);
        client.StateChanged += states.Enqueue;
        client.Start();
        Wait.For(() => Volatile.Read(ref frames) > 20 && client.Statistics.ModelDefinitions == 1, Patience, "first frames");

        first.Dispose();
        var noticed = Wait.For(() => client.State == NatNetConnectionState.Lost, TimeSpan.FromSeconds(2.5), "client notices the loss");
        Assert.True(noticed < TimeSpan.FromSeconds(2), $"noticed after {noticed.TotalMilliseconds:0} ms");
        Thread.Sleep(500);

        // The definitions are set before the server listens: the reconnecting client asks for them at once, and a server
        // that answered before they were set sent empty ones (a race that failed this test on CI).
        using var second = Loopback.Server(commandPort: commandPort, dataPort: dataPort,
            beforeStart: s => s.SetModelDefinitions(TestFrames.Definitions("Second")));
        pump.Retarget(second);
        var before = Volatile.Read(ref frames);
        var resumed = Wait.For(() => Volatile.Read(ref frames) > before + 5, TimeSpan.FromSeconds(2.5), "frames from the restarted server");
        Assert.True(resumed < TimeSpan.FromSeconds(2), $"resumed after {resumed.TotalMilliseconds:0} ms");
        Assert.Equal(NatNetConnectionState.Connected, client.State);
        Wait.For(() => client.Statistics.ModelDefinitions == 2, Patience, "model definitions asked again");
        Assert.Equal("Second", ((MarkerSetDescription)client.ModelDefinitions!.Descriptions[0]).Name);
        Assert.Equal(1, client.LostCount);
        Assert.Equal([NatNetConnectionState.Connecting, NatNetConnectionState.Connected, NatNetConnectionState.Lost, NatNetConnectionState.Connected], states.ToArray());
    }

    [Fact]
    public async Task MalformedFlood_IsCounted_AndClientAndServerKeepWorking()
    {
        using var server = Loopback.Server();
        server.FrameRateHz = 100;
        using var pump = new FramePump(server);
        using var client = Loopback.Client(server);
        var frames = 0;
        client.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) => Interlocked.Increment(ref frames);
        client.Start();
        Wait.For(() => Volatile.Read(ref frames) > 10, Patience, "frames before the flood");

        var random = new Random(1234);
        var good = TestFrames.Fill(new FrameOfData(), 1, 20).ToPacket(NatNetVersion.V4_1);
        using var flood = Loopback.RawSocket();
        var clientEndPoint = client.LocalCommandEndPoint!;
        for (var i = 0; i < 3000; i++)
        {
            byte[] junk;
            switch (i % 4)
            {
                case 0:
                    junk = new byte[random.Next(0, 600)];
                    random.NextBytes(junk);
                    break;
                case 1:
                    // A frame cut short, header still claiming the full size.
                    junk = good[..random.Next(1, good.Length)];
                    break;
                case 2:
                    // A frame cut short with a header that agrees: the frame reader finds the truncation.
                    junk = good[..random.Next(5, good.Length - 1)];
                    BitConverter.TryWriteBytes(junk.AsSpan(2), (ushort)(junk.Length - 4));
                    break;
                default:
                    // A frame with one count byte corrupted.
                    junk = (byte[])good.Clone();
                    junk[random.Next(4, 40)] = (byte)random.Next(256);
                    BitConverter.TryWriteBytes(junk.AsSpan(2), (ushort)(junk.Length - 4));
                    break;
            }
            flood.SendTo(junk, server.CommandEndPoint);
            if (i % 4 != 0)
            {
                // Random bytes could spell a valid SERVERINFO for the client; frames cannot.
                flood.SendTo(junk, clientEndPoint);
            }
            if (i % 200 == 0)
            {
                Thread.Sleep(1);
            }
        }
        var after = Volatile.Read(ref frames);
        Wait.For(() => Volatile.Read(ref frames) > after + 20, Patience,
            $"frames after the flood (state {client.State}, frames {Volatile.Read(ref frames)}/{after}, pump {pump.Sent}, server sent {server.Statistics.FramesSent}, clients {server.ClientCount}, client malformed {client.Statistics.Malformed}, server malformed {server.Statistics.Malformed}, packets {client.Statistics.Packets})");
        Assert.True(server.Statistics.Malformed.Total > 100, "server malformed: " + server.Statistics.Malformed);
        Assert.True(client.Statistics.Malformed.Total > 100, "client malformed: " + client.Statistics.Malformed);
        Assert.True(client.Statistics.Malformed[NatNetReadStatus.PayloadSizeMismatch] > 0);
        Assert.True(client.Statistics.Malformed[NatNetReadStatus.Truncated] + client.Statistics.Malformed[NatNetReadStatus.InvalidCount] > 0);
        Assert.Equal(0, client.Statistics.HandlerErrors);
        Assert.Equal(NatNetConnectionState.Connected, client.State);
        var rate = await client.SendRequestAsync("FrameRate", TimeSpan.FromSeconds(1));
        Assert.Equal(100f, rate.Response!.ValueAsSingle);
    }

    [Fact]
    public async Task Discovery_FindsTheServer()
    {
        using var server = Loopback.Server();
        var found = await NatNetDiscovery.DiscoverAsync([server.CommandEndPoint], TimeSpan.FromMilliseconds(500), IPAddress.Loopback);
        var s = Assert.Single(found);
        Assert.Equal(server.CommandEndPoint, s.EndPoint);
        Assert.Equal("MarkerRepair", s.Info.Sender.AppName);
        Assert.Equal(1, server.Statistics.Discoveries);
    }

    [Fact]
    public void FrameTooLargeForOneDatagram_IsReportedAndNotSent()
    {
        var logs = new ConcurrentQueue<string>();
        using var server = Loopback.Server(log: (_, m) => logs.Enqueue(m));
        using var socket = Loopback.RawSocket();
        Loopback.Send(socket, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Receive(socket, NatNetMessageId.ServerInfo, Patience);
        var huge = TestFrames.Fill(new FrameOfData(), 5, 3000);
        var result = server.SendFrame(huge);
        Assert.Equal(NatNetWriteStatus.PayloadTooLarge, result.Status);
        Assert.Equal(1, server.Statistics.FramesTooLarge);
        Assert.Equal(0, server.Statistics.FramesSent);
        Assert.Contains(logs, m => m.Contains("frame 5 not sent", StringComparison.Ordinal));
        Assert.True(server.SendFrame(TestFrames.Fill(new FrameOfData(), 6)).IsSuccess);
        var (packet, _) = Loopback.Receive(socket, NatNetMessageId.FrameOfData, Patience);
        NatNetPacket.TryRead(packet, out var p);
        var f = new FrameOfData();
        FrameOfData.TryRead(p.Payload, NatNetVersion.V4_1, f, out _);
        Assert.Equal(6, f.FrameNumber);
    }

    [Fact]
    public void Bind_PortInUseOrAddressNotLocal_ThrowsNatNetBindException()
    {
        using var first = Loopback.Server();
        var inUse = Assert.Throws<NatNetBindException>(() => Loopback.Server(commandPort: first.CommandEndPoint.Port));
        Assert.Equal(NatNetBindFailure.PortInUse, inUse.Failure);
        Assert.Contains(first.CommandEndPoint.Port.ToString(System.Globalization.CultureInfo.InvariantCulture), inUse.Message, StringComparison.Ordinal);

        // 192.0.2.1 (TEST-NET-1) is never a local address; binding fails before anything is sent.
        using var notLocal = new NatNetServer(new NatNetServerOptions { Address = IPAddress.Parse("192.0.2.1"), CommandPort = 0, DataPort = 0 });
        var e = Assert.Throws<NatNetBindException>(notLocal.Start);
        Assert.Equal(NatNetBindFailure.AddressNotLocal, e.Failure);
        Assert.Contains("not an address of this machine", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void SendFrame_InSteadyState_AllocatesNothing()
    {
        using var server = Loopback.Server(NatNetStreamingMode.Unicast);
        using var a = Loopback.RawSocket();
        using var b = Loopback.RawSocket();
        Loopback.Send(a, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Send(b, Loopback.VendorConnect(new NatNetVersion(3, 1)), server.CommandEndPoint);
        Wait.For(() => server.ClientCount == 2, Patience, "two clients");
        var frame = TestFrames.Fill(new FrameOfData(), 1, 50);
        for (var i = 0; i < 10; i++)
        {
            server.SendFrame(frame);
        }
        // Frame numbers go on increasing from run to run.
        var next = 0;
        var allocated = AllocationProbe.Least(() =>
        {
            for (var end = next + 500; next < end; next++)
            {
                frame.FrameNumber = next;
                Assert.True(server.SendFrame(frame).IsSuccess);
            }
        });
        Assert.Equal(0, allocated);
    }

    [Fact]
    public void ClientReceiveLoop_InSteadyState_AllocatesNothingPerFrame()
    {
        using var server = Loopback.Server();
        using var pump = new FramePump(server, rateHz: 500, markers: 50);
        using var client = Loopback.Client(server);
        // After 100 frames of warm-up, three windows of 300 frames each, read on the receive thread (so not with
        // AllocationProbe, but the same way): the least of the three must be 0. A stray allocation of the runtime's
        // (a late rejit on a loaded machine) only adds to one window; a per-frame allocation shows in all three.
        var marks = new long[4];
        var frames = 0;
        client.FrameReceived += (FrameOfData f, in NatNetFrameTiming t) =>
        {
            var n = frames + 1;
            if (n >= 100 && n <= 1000 && (n - 100) % 300 == 0)
            {
                marks[(n - 100) / 300] = GC.GetAllocatedBytesForCurrentThread();
            }
            Volatile.Write(ref frames, n); // publishes the mark too
        };
        client.Start();
        Wait.For(() => Volatile.Read(ref frames) >= 1000, TimeSpan.FromSeconds(15), "1000 frames");
        var least = Math.Min(marks[1] - marks[0], Math.Min(marks[2] - marks[1], marks[3] - marks[2]));
        Assert.Equal(0, least);
    }
}
