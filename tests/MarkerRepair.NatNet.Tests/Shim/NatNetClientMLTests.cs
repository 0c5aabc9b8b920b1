using System.Collections.Concurrent;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Tests.Transport;
using MarkerRepair.NatNet.Transport.Server;
using MarkerRepair.NatNet.Transport.Streaming;
using NatNetML;

namespace MarkerRepair.NatNet.Tests.Shim;

[Collection(LoopbackTestGroup.Name)]
public sealed class NatNetClientMLTests
{
    private static Take MakeTake()
    {
        var take = new Take(100, 1, ["Derrick:LASI", "Derrick:RASI", "Bat:M1"], 400);
        var body = new RigidBodyTrack("Bat", "5", RigidBodyKind.RigidBody, 400);
        var attached = new AttachedMarkerTrack("Bat:M1", "", 400);
        body.Markers.Add(attached);
        take.RigidBodies.Add(body);
        for (var f = 0; f < 400; f++)
        {
            take.Set(f, 0, new Vec3(0.001 * f, 1, 2));
            take.Set(f, 1, new Vec3(0.5, 1.5, 2.5));
            take.Set(f, 2, new Vec3(1.1, 0, 0));
            body.Positions[f] = new Vec3(1, 0, 0);
            body.Rotations[f] = Quat.Identity;
            attached.Positions[f] = new Vec3(1.1, 0, 0);
        }
        return take;
    }

    private static (NatNetServer Server, TakeStreamer Streamer) Serve()
    {
        var streamer = new TakeStreamer(MakeTake(), new TakeStreamerOptions { Loop = true });
        var server = Loopback.Server(handler: streamer.HandleRequest);
        streamer.Start(server);
        return (server, streamer);
    }

    [Fact]
    public void Connect_ThenDescriptionDefinitionsFramesAndRequests_WorkAsNatNetML()
    {
        var (server, streamer) = Serve();
        using var serving = server;
        using var streaming = streamer;
        using var client = new NatNetClientML();
        Assert.Equal([4, 2, 0, 0], client.NatNetVersion());
        var rc = client.Connect(new NatNetClientML.ConnectParams
        {
            ConnectionType = ConnectionType.Unicast,
            ServerAddress = "127.0.0.1",
            LocalAddress = "127.0.0.1",
            ServerCommandPort = (ushort)server.CommandEndPoint.Port,
        });
        Assert.Equal(0, rc);

        var description = new ServerDescription();
        Assert.Equal(0, client.GetServerDescription(description));
        Assert.True(description.HostPresent);
        Assert.Equal("MarkerRepair", description.HostApp);
        Assert.Equal(new byte[] { 4, 1, 0, 0 }, description.NatNetVersion);
        Assert.True(description.bConnectionInfoValid);
        Assert.Equal(server.DataEndPoint.Port, description.ConnectionDataPort);
        Assert.Equal(new byte[] { 127, 0, 0, 1 }, description.HostComputerAddress);

        Assert.True(client.GetDataDescriptions(out var descriptions));
        var derrick = (MarkerSet)descriptions.Single(d => d.type == (int)DataDescriptorType.eMarkerSetData && ((MarkerSet)d).Name == "Derrick");
        Assert.Equal(["LASI", "RASI"], derrick.MarkerNames);
        Assert.Equal(2, derrick.nMarkers);
        var bat = (RigidBody)descriptions.Single(d => d.type == (int)DataDescriptorType.eRigidbodyData);
        Assert.Equal(("Bat", 5, 1, "M1"), (bat.Name, bat.ID, bat.nMarkers, bat.MarkerNames[0]));
        Assert.Equal(0.1f, bat.MarkerPositions[0, 0], 5);

        var frames = new ConcurrentQueue<(int Frame, int Markers, int FirstId, short Params, float X, int Bodies, bool Tracked, string Set)>();
        client.OnFrameReady += (data, sender) =>
        {
            Assert.Same(client, sender);
            frames.Enqueue((data.iFrame, data.nMarkers, data.LabeledMarkers[0].ID, data.LabeledMarkers[0].parameters, data.LabeledMarkers[0].x,
                data.nRigidBodies, data.RigidBodies[0].Tracked, data.MarkerSets[0].MarkerSetName));
        };
        Wait.For(() => frames.Count >= 20, TimeSpan.FromSeconds(3), "20 frames through OnFrameReady");
        var list = frames.ToArray();
        for (var i = 1; i < list.Length; i++)
        {
            Assert.True(list[i].Frame > list[i - 1].Frame, "frame numbers increase");
        }
        var f0 = list[0];
        Assert.Equal(3, f0.Markers);
        Assert.Equal(1 << 16 | 1, f0.FirstId);
        Assert.Equal(0x0A, f0.Params);
        Assert.Equal(((f0.Frame - 1) % 400) * 0.001f, f0.X, 5);
        Assert.Equal((1, true, "Derrick"), (f0.Bodies, f0.Tracked, f0.Set));

        var last = client.GetLastFrameOfData();
        Assert.NotNull(last);
        var copiedFrame = last.iFrame;
        last.LabeledMarkers[0].x = 99;
        Thread.Sleep(50);
        var again = client.GetLastFrameOfData()!;
        Assert.NotEqual(99, again.LabeledMarkers[0].x);
        Assert.True(again.iFrame >= copiedFrame);

        Assert.Equal(0, client.SendMessageAndWait("FrameRate", out var response, out var size));
        Assert.Equal(4, size);
        Assert.Equal(100f, BitConverter.ToSingle(response, 0));
        Assert.Equal((int)ErrorCode.External, client.SendMessageAndWait("NoSuchRequest", 2, 200, out _, out _));
        Assert.Equal(0, client.SendMessageAndWait("TimelineStop", out _, out _));
        Assert.True(streamer.IsPaused);

        var latency = client.SecondsSinceHostTimestamp((ulong)System.Diagnostics.Stopwatch.GetTimestamp());
        Assert.True(double.IsNaN(latency) || Math.Abs(latency) < 0.05, $"latency of a 'now' stamp: {latency}");

        Assert.Equal(0, client.Disconnect());
        Assert.Equal((int)ErrorCode.InvalidOperation, client.GetServerDescription(new ServerDescription()));
        Assert.Equal((int)ErrorCode.InvalidOperation, client.SendMessageAndWait("FrameRate", out _, out _));
    }

    [Fact]
    public void Connect_WithNoServer_ReturnsNetworkError_AndBadAddress_InvalidArgument()
    {
        using var client = new NatNetClientML { ConnectTimeoutMilliseconds = 300 };
        using var probe = Loopback.RawSocket();
        var silentPort = ((System.Net.IPEndPoint)probe.LocalEndPoint!).Port;
        Assert.Equal((int)ErrorCode.Network, client.Connect(new NatNetClientML.ConnectParams
        {
            ConnectionType = ConnectionType.Unicast,
            ServerAddress = "127.0.0.1",
            LocalAddress = "127.0.0.1",
            ServerCommandPort = (ushort)silentPort,
        }));
        Assert.Equal((int)ErrorCode.InvalidArgument, client.Connect(new NatNetClientML.ConnectParams { ServerAddress = "not an address" }));
        Assert.Null(client.GetLastFrameOfData());
        Assert.False(client.GetDataDescriptions(out var none));
        Assert.Empty(none);
    }
}
