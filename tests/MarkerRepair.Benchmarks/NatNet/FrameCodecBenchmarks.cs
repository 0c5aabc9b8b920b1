using System.Numerics;
using BenchmarkDotNet.Attributes;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.Benchmarks.NatNet;

/// <summary>
/// Decode and encode of one NatNet 4.1 frame: 50 labeled markers (and a 50-marker set plus "all"),
/// 13 rigid bodies and a 21-bone skeleton, into and from a reused <see cref="FrameOfData"/>.
/// Run: <c>dotnet run -c Release --project tests/MarkerRepair.Benchmarks -- --filter '*FrameCodec*'</c>.
/// </summary>
[MemoryDiagnoser]
public class FrameCodecBenchmarks
{
    private readonly byte[] _packet = new byte[NatNetLimits.MaxPacketBytes];
    private readonly byte[] _output = new byte[NatNetLimits.MaxPacketBytes];
    private readonly FrameOfData _frame = new();
    private readonly FrameOfData _source = new();
    private int _packetLength;

    [GlobalSetup]
    public void Setup()
    {
        Build(_source);
        var r = _source.TryWrite(_packet, NatNetVersion.V4_1);
        if (!r.IsSuccess)
        {
            throw new InvalidOperationException(r.ToString());
        }
        _packetLength = r.BytesWritten;
        Decode();
    }

    /// <summary>Bytes of the benchmark packet.</summary>
    public int PacketLength => _packetLength;

    [Benchmark]
    public int Decode()
    {
        NatNetPacket.TryRead(_packet.AsSpan(0, _packetLength), out var packet);
        FrameOfData.TryRead(packet.Payload, NatNetVersion.V4_1, _frame, out var consumed);
        return consumed;
    }

    [Benchmark]
    public int Encode() => _source.TryWrite(_output, NatNetVersion.V4_1).BytesWritten;

    [Benchmark]
    public int DecodeAndEncode()
    {
        Decode();
        return _frame.TryWrite(_output, NatNetVersion.V4_1).BytesWritten;
    }

    private static Quaternion Q(int i) => Quaternion.Normalize(new Quaternion(0.01f * i, 0.5f, -0.02f * i, 0.86f));

    private static void Build(FrameOfData f)
    {
        f.Clear();
        f.FrameNumber = 162734;
        var positions = new Vector3[50];
        for (var i = 0; i < positions.Length; i++)
        {
            positions[i] = new Vector3(0.01f * i, 1 + (0.005f * i), -0.02f * i);
        }
        f.AddMarkerSet("Derrick", positions);
        f.AddMarkerSet("all", positions);
        for (var r = 0; r < 13; r++)
        {
            f.AddRigidBody(new RigidBodyData(r + 1, new Vector3(0.1f * r, 1.2f, -0.3f), Q(r), 0.0004f, RigidBodyParams.TrackingValid));
        }
        var bones = new RigidBodyData[21];
        for (var b = 0; b < bones.Length; b++)
        {
            bones[b] = new RigidBodyData(LabeledMarker.MakeId(1, b + 1), new Vector3(0, 0.05f * b, 0), Q(b), 0.0003f, RigidBodyParams.TrackingValid);
        }
        f.AddSkeleton(1, bones);
        for (var i = 0; i < positions.Length; i++)
        {
            f.LabeledMarkers.Add(new LabeledMarker(LabeledMarker.MakeId(1, i + 1), positions[i], 0.014f,
                LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, 0.0002f));
        }
        f.Timestamp = 1356.1166666;
        f.CameraMidExposureTimestamp = 1_416_498_545_000;
        f.CameraDataReceivedTimestamp = 1_416_498_546_000;
        f.TransmitTimestamp = 1_416_498_547_000;
        f.PrecisionTimestampSeconds = 1_700_000_000;
        f.PrecisionTimestampFractionalSeconds = 123_456;
    }
}
