using MarkerRepair.NatNet.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>The real NatNet captures in shared/data/natnet, with the version each was recorded at (from their README.txt).</summary>
internal static class NatNetCaptures
{
    public const string PythonNatNet = "natnet/python_natnet/test_data/";
    public const string NatNetDecode = "natnet/natnet-decode/tests/data/";
    public const string Traffic = PythonNatNet + "raw/traffic.pcapng";
    public const string SampleClientOutput = PythonNatNet + "raw/SampleClient_output.txt";

    /// <summary>Every .bin capture and its NatNet version.</summary>
    public static readonly (string File, NatNetVersion Version)[] All =
    [
        (PythonNatNet + "connect_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "discovery_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "echorequest_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "echoresponse_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "mocapframe_packet_occluded_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "mocapframe_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "modeldef_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "requestmodeldef_packet_v3.bin", NatNetVersion.V3_0),
        (PythonNatNet + "serverinfo_packet_v3.bin", NatNetVersion.V3_0),
        (NatNetDecode + "frame-motive-1.5.0-000.bin", NatNetVersion.V2_5),
        (NatNetDecode + "frame-motive-1.5.0-001.bin", NatNetVersion.V2_5),
        (NatNetDecode + "frame-motive-1.5.0-002.bin", NatNetVersion.V2_5),
        (NatNetDecode + "frame-motive-1.7.2-000.bin", NatNetVersion.V2_7),
        (NatNetDecode + "frame-motive-1.7.2-001.bin", NatNetVersion.V2_7),
        (NatNetDecode + "frame-motive-1.7.2-002.bin", NatNetVersion.V2_7),
        (NatNetDecode + "frame-motive-1.9.0-000.bin", NatNetVersion.V2_9),
        (NatNetDecode + "frame-motive-1.9.0-001.bin", NatNetVersion.V2_9),
        (NatNetDecode + "frame-motive-1.9.0-002.bin", NatNetVersion.V2_9),
    ];

    public static byte[] Read(string relative) => File.ReadAllBytes(SharedData.File(relative));

    public static TheoryData<string, string> Theory()
    {
        var data = new TheoryData<string, string>();
        foreach (var (file, version) in All)
        {
            data.Add(file, version.ToString());
        }
        return data;
    }

    /// <summary>The payload of a capture (its header checked).</summary>
    public static byte[] Payload(byte[] packet)
    {
        var r = NatNetPacket.TryRead(packet, out var p);
        Assert.True(r.IsSuccess, r.ToString());
        Assert.Equal(0, p.TrailingBytes);
        return p.Payload.ToArray();
    }
}
