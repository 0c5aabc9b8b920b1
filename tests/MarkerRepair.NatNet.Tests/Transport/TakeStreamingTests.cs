using System.Diagnostics;
using System.Numerics;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Streaming;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Transport;

[Collection(LoopbackTestGroup.Name)]
public sealed class TakeStreamingTests
{
    /// <summary>4 markers over 100 frames at 200 Hz; marker "Derrick:RASI" missing in frame 10; rigid body "Bat" (ID 5) at (1, 0, 0)
    /// with its marker "Bat:M1" 0.1 m along its X.</summary>
    private static Take MakeTake(UpAxis up = UpAxis.Y, int frames = 100)
    {
        var take = new Take(200, 1000, ["Derrick:LASI", "Derrick:RASI", "Bat:M1", "Loose"], frames) { UpAxis = up };
        var body = new RigidBodyTrack("Bat", "5", RigidBodyKind.RigidBody, frames);
        var attached = new AttachedMarkerTrack("Bat:M1", "", frames);
        body.Markers.Add(attached);
        take.RigidBodies.Add(body);
        take.RigidBodies.Add(new RigidBodyTrack("Hip", "9", RigidBodyKind.Bone, frames));
        for (var f = 0; f < frames; f++)
        {
            take.Set(f, 0, new Vec3(0.1 * f, 1, 2));
            take.Set(f, 1, new Vec3(0.2, 1.1, 2.1));
            take.Set(f, 2, new Vec3(1.1, 0, 0));
            take.Set(f, 3, new Vec3(-1, -2, -3));
            body.Positions[f] = new Vec3(1, 0, 0);
            body.Rotations[f] = Quat.Identity;
            body.MeanErrorMetres[f] = 0.0005f;
            attached.Positions[f] = new Vec3(1.1, 0, 0);
        }
        take.Set(10, 1, Vec3.Missing);
        return take;
    }

    [Fact]
    public void Builder_OneMarkerSetPerAssetPrefix_WithStableIds()
    {
        var builder = new TakeFrameBuilder(MakeTake());
        Assert.Equal(["Derrick", "Bat", "Markers"], builder.MarkerSetNames);
        Assert.Equal([1, 5, 2], builder.ModelIds);
        Assert.Equal(LabeledMarker.MakeId(1, 1), builder.LabeledMarkerId(0));
        Assert.Equal(LabeledMarker.MakeId(1, 2), builder.LabeledMarkerId(1));
        Assert.Equal(LabeledMarker.MakeId(5, 1), builder.LabeledMarkerId(2));
        Assert.Equal(LabeledMarker.MakeId(2, 1), builder.LabeledMarkerId(3));
        Assert.Equal(1, builder.MarkerIndexOf(LabeledMarker.MakeId(1, 2)));

        var d = builder.ModelDefinitions.Descriptions;
        Assert.Equal(5, d.Count);
        var derrick = Assert.IsType<MarkerSetDescription>(d[0]);
        Assert.Equal("Derrick", derrick.Name);
        Assert.Equal(["LASI", "RASI"], derrick.MarkerNames);
        Assert.Equal(["Loose"], Assert.IsType<MarkerSetDescription>(d[2]).MarkerNames);
        var all = Assert.IsType<MarkerSetDescription>(d[3]);
        Assert.Equal("all", all.Name);
        Assert.Equal(4, all.MarkerNames.Count);
        var bat = Assert.IsType<RigidBodyDescription>(d[4]);
        Assert.Equal(("Bat", 5, -1), (bat.Name, bat.Id, bat.ParentId));
        var marker = Assert.Single(bat.Markers);
        Assert.Equal("M1", marker.Name);
        Assert.Equal(0.1f, marker.Offset.X, 5);

        // The definitions survive the wire at 4.1.
        var packet = builder.ModelDefinitions.ToPacket(NatNetVersion.V4_1);
        NatNetPacket.TryRead(packet, out var p);
        Assert.True(ModelDefinitionsMessage.TryRead(p.Payload, NatNetVersion.V4_1, out var back, out _).IsSuccess);
        Assert.Equal(5, back.Descriptions.Count);
    }

    [Fact]
    public void Fill_LeavesMissingMarkersOutOfTheLabeledList_AndZeroesThemInTheirSet()
    {
        var builder = new TakeFrameBuilder(MakeTake());
        var frame = new FrameOfData();
        builder.Fill(10, frame, 1010, 0.05);
        Assert.Equal(1010, frame.FrameNumber);
        Assert.Equal(0.05, frame.Timestamp);
        Assert.Equal(3, frame.LabeledMarkers.Count);
        Assert.DoesNotContain(frame.LabeledMarkers.AsSpan().ToArray(), m => m.Id == LabeledMarker.MakeId(1, 2));
        var lasi = frame.LabeledMarkers[0];
        Assert.Equal(new Vector3(1f, 1, 2), lasi.Position);
        Assert.Equal(LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, lasi.Params);
        Assert.Equal(0.014f, lasi.Size);
        Assert.Equal(Vector3.Zero, frame.GetMarkerSetMarkers(0)[1]);
        Assert.Equal(4, frame.MarkerSets.Count);
        var body = Assert.Single(frame.RigidBodies.AsSpan().ToArray());
        Assert.Equal(5, body.Id);
        Assert.True(body.TrackingValid);
        Assert.Equal(0.0005f, body.MeanError);

        builder.Fill(11, frame, 1011, 0.055);
        Assert.Equal(4, frame.LabeledMarkers.Count);
    }

    [Fact]
    public void Fill_ZUpTake_IsRotatedToYUp()
    {
        var builder = new TakeFrameBuilder(MakeTake(UpAxis.Z));
        Assert.True(builder.RotatesZUpToYUp);
        var frame = new FrameOfData();
        builder.Fill(0, frame, 0, 0);
        Assert.Equal(new Vector3(-1, -3, 2), frame.LabeledMarkers[3].Position);
        var q = frame.RigidBodies[0].Orientation;
        var up = Vector3.Transform(Vector3.UnitZ, q);
        Assert.Equal(1f, up.Y, 5);
        Assert.False(new TakeFrameBuilder(MakeTake(UpAxis.Z), new TakeFrameBuilderOptions { ConvertZUpToYUp = false }).RotatesZUpToYUp);
    }

    [Fact]
    public void Fill_AllocatesNothingOnceWarm()
    {
        var builder = new TakeFrameBuilder(MakeTake());
        var frame = new FrameOfData();
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        builder.Fill(0, frame, 0, 0);
        frame.TryWrite(buffer, NatNetVersion.V4_1);
        // The builder keeps no per-frame state, so every run fills the take's 100 frames again.
        var allocated = AllocationProbe.Least(() =>
        {
            for (var f = 0; f < 100; f++)
            {
                builder.Fill(f, frame, f, f / 200.0);
                frame.TryWrite(buffer, NatNetVersion.V4_1);
            }
        });
        Assert.Equal(0, allocated);
    }

    [Fact]
    public async Task Streamer_PlaysEveryFrameInOrder_AtTheNativeRate()
    {
        using var server = Loopback.Server();
        using var socket = Loopback.RawSocket();
        Loopback.Send(socket, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Receive(socket, NatNetMessageId.ServerInfo, TimeSpan.FromSeconds(2));
        using var streamer = new TakeStreamer(MakeTake());
        streamer.Start(server);
        var frame = new FrameOfData();
        var stamps = new List<long>();
        var scheduled = new List<long>();
        for (var i = 0; i < 100; i++)
        {
            var (packet, _) = Loopback.Receive(socket, NatNetMessageId.FrameOfData, TimeSpan.FromSeconds(2));
            stamps.Add(Stopwatch.GetTimestamp());
            NatNetPacket.TryRead(packet, out var p);
            Assert.True(FrameOfData.TryRead(p.Payload, NatNetVersion.V4_1, frame, out _).IsSuccess);
            Assert.Equal(1000 + i, frame.FrameNumber);
            Assert.Equal(i / 200.0, frame.Timestamp, 9);
            Assert.True(frame.CameraMidExposureTimestamp > 0 && frame.TransmitTimestamp >= frame.CameraMidExposureTimestamp);
            scheduled.Add(frame.CameraMidExposureTimestamp);
        }
        await streamer.Completion.WaitAsync(TimeSpan.FromSeconds(2));
        Assert.Equal(100, streamer.FramesSent);
        Assert.Equal(1, streamer.Loops);
        // The capture stamps are the schedule: exactly one period (5 ms) apart.
        for (var i = 1; i < scheduled.Count; i++)
        {
            Assert.Equal(Stopwatch.Frequency / 200.0, scheduled[i] - scheduled[i - 1], 1.0);
        }
        // The arrivals follow it (loosely: the machine is shared).
        var seconds = (stamps[^1] - stamps[0]) / (double)Stopwatch.Frequency;
        Assert.InRange(seconds, 99 / 200.0 - 0.05, 99 / 200.0 + 0.15);
        Assert.Equal(200f, server.FrameRateHz);
        Assert.Same(streamer.Builder.ModelDefinitions, server.ModelDefinitions);
    }

    [Fact]
    public async Task Streamer_LoopAndSpeed_KeepFrameNumbersIncreasing_AndTimelineStopPauses()
    {
        using var server = Loopback.Server();
        using var streamer = new TakeStreamer(MakeTake(frames: 40), new TakeStreamerOptions { Loop = true, Speed = 4, MaxFrames = 100 });
        using var socket = Loopback.RawSocket();
        Loopback.Send(socket, Loopback.VendorConnect(), server.CommandEndPoint);
        Loopback.Receive(socket, NatNetMessageId.ServerInfo, TimeSpan.FromSeconds(2));
        var sw = Stopwatch.StartNew();
        streamer.Start(server);
        var frame = new FrameOfData();
        var last = 0;
        for (var i = 0; i < 100; i++)
        {
            var (packet, _) = Loopback.Receive(socket, NatNetMessageId.FrameOfData, TimeSpan.FromSeconds(2));
            NatNetPacket.TryRead(packet, out var p);
            FrameOfData.TryRead(p.Payload, NatNetVersion.V4_1, frame, out _);
            last = frame.FrameNumber;
        }
        await streamer.Completion.WaitAsync(TimeSpan.FromSeconds(2));
        Assert.Equal(1099, last);
        Assert.Equal(2, streamer.Loops);
        Assert.InRange(sw.Elapsed.TotalSeconds, 99 / 800.0 * 0.95, 1.0);

        using var paused = new TakeStreamer(MakeTake(), new TakeStreamerOptions { Loop = true });
        Assert.NotNull(paused.HandleRequest("TimelineStop", new System.Net.IPEndPoint(0, 0)));
        paused.Start(server);
        Thread.Sleep(150);
        Assert.Equal(0, paused.FramesSent);
        Assert.Null(paused.HandleRequest("FrameRate", new System.Net.IPEndPoint(0, 0)));
        paused.HandleRequest("TimelinePlay", new System.Net.IPEndPoint(0, 0));
        Wait.For(() => paused.FramesSent > 5, TimeSpan.FromSeconds(2), "frames after TimelinePlay");
    }
}
