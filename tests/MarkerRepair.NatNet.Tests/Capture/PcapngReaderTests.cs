using System.Net;
using MarkerRepair.NatNet.Capture;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Tests.Protocol;
using MarkerRepair.Tests;

namespace MarkerRepair.NatNet.Tests.Capture;

public sealed class PcapngReaderTests
{
    private static readonly IPEndPoint Motive = new(IPAddress.Parse("192.168.0.106"), 1511);
    private static readonly IPEndPoint Group = new(IPAddress.Parse("239.255.42.99"), 1511);

    [Theory]
    [InlineData(false)]
    [InlineData(true)]
    public void Read_RealTrafficRewrittenInEitherByteOrder_GivesTheSameDatagrams(bool bigEndian)
    {
        var original = UdpCapture.ReadUdpDatagrams(SharedData.File(NatNetCaptures.Traffic));
        var writer = new PcapngTestWriter(bigEndian).Section().Interface(1);
        var epoch = DateTimeOffset.UnixEpoch;
        foreach (var d in original)
        {
            var micros = (ulong)((d.Timestamp - epoch).Ticks / 10);
            writer.Enhanced(0, micros, PcapngTestWriter.Ethernet(PcapngTestWriter.Udp(d.Source, d.Destination, d.Payload.ToArray())));
        }

        var again = UdpCapture.ReadUdpDatagrams(writer.ToArray());

        Assert.Equal(original.Count, again.Count);
        for (var i = 0; i < original.Count; i++)
        {
            Assert.Equal(original[i].Timestamp, again[i].Timestamp);
            Assert.Equal(original[i].Source, again[i].Source);
            Assert.Equal(original[i].Destination, again[i].Destination);
            Assert.Equal(original[i].Payload.ToArray(), again[i].Payload.ToArray());
        }
    }

    [Theory]
    [InlineData((ushort)1, "ethernet")]
    [InlineData((ushort)1, "vlan")]
    [InlineData((ushort)113, "sll")]
    [InlineData((ushort)0, "loopback")]
    [InlineData((ushort)101, "raw")]
    public void Read_LinkTypes_ExtractUdp(ushort linkType, string framing)
    {
        var payload = EmptyMessage.KeepAlive.ToPacket(NatNetVersion.V3_0);
        var ip = PcapngTestWriter.Udp(Motive, Group, payload);
        var frame = framing switch
        {
            "ethernet" => PcapngTestWriter.Ethernet(ip),
            "vlan" => PcapngTestWriter.Ethernet(ip, vlan: true),
            "sll" => PcapngTestWriter.LinuxCooked(ip),
            "loopback" => PcapngTestWriter.Loopback(ip),
            _ => ip,
        };
        var file = new PcapngTestWriter(false).Section().Interface(linkType, tsresol: 9).Custom(0x0BAD).Enhanced(0, 1_500_000_000_123_456_789UL, frame).ToArray();

        var d = Assert.Single(UdpCapture.ReadUdpDatagrams(file));

        Assert.Equal(Motive, d.Source);
        Assert.Equal(Group, d.Destination);
        Assert.Equal(payload, d.Payload.ToArray());
        Assert.Equal(DateTimeOffset.FromUnixTimeSeconds(1_500_000_000).AddTicks(1_234_567), d.Timestamp);
    }

    [Fact]
    public void Read_SimplePacketBlock_HasNoTimestamp()
    {
        var payload = new EchoRequestMessage(5).ToPacket(NatNetVersion.V3_0);
        var file = new PcapngTestWriter(true).Section().Interface(1).Simple(PcapngTestWriter.Ethernet(PcapngTestWriter.Udp(Motive, Group, payload))).ToArray();

        var d = Assert.Single(UdpCapture.ReadUdpDatagrams(file));

        Assert.Equal(payload, d.Payload.ToArray());
        Assert.Equal(DateTimeOffset.MinValue, d.Timestamp);
    }

    [Fact]
    public void Read_FragmentedIpv4_IsReassembled()
    {
        // a 4.1 frame larger than one Ethernet MTU, as Motive sends with many markers
        var payload = SampleFrames.Rich(NatNetVersion.V4_1, markers: 120).ToPacket(NatNetVersion.V4_1);
        Assert.True(payload.Length > 3000);
        byte[] udp = [.. PcapngTestWriter.UdpHeader(Motive, Group, payload), .. payload];
        var writer = new PcapngTestWriter(false).Section().Interface(1);
        var fragments = new List<byte[]>();
        for (var offset = 0; offset < udp.Length; offset += 1480)
        {
            var n = Math.Min(1480, udp.Length - offset);
            var more = offset + n < udp.Length;
            fragments.Add([.. PcapngTestWriter.Ipv4Header(Motive.Address, Group.Address, n, 77, offset, more), .. udp.AsSpan(offset, n)]);
        }
        // out of order: last first
        writer.Enhanced(0, 10, PcapngTestWriter.Ethernet(fragments[^1]));
        for (var i = 0; i < fragments.Count - 1; i++)
        {
            writer.Enhanced(0, 11 + (ulong)i, PcapngTestWriter.Ethernet(fragments[i]));
        }

        var d = Assert.Single(UdpCapture.ReadUdpDatagrams(writer.ToArray()));

        Assert.Equal(payload, d.Payload.ToArray());
        var frame = new FrameOfData();
        Assert.True(NatNetDispatcher.TryDecode(d.Payload.Span, NatNetVersion.V4_1, frame, out _, out var unread).IsSuccess);
        Assert.Equal(0, unread);
        Assert.Equal(120, frame.LabeledMarkers.Count);
    }

    [Fact]
    public void Read_NonUdpPackets_AreSkipped()
    {
        var tcp = PcapngTestWriter.Udp(Motive, Group, [1, 2, 3]);
        tcp[9] = 6;
        byte[] arp = [.. new byte[12], 0x08, 0x06, .. new byte[28]];
        var file = new PcapngTestWriter(false).Section().Interface(1).Enhanced(0, 1, PcapngTestWriter.Ethernet(tcp)).Enhanced(0, 2, arp).ToArray();
        Assert.Empty(UdpCapture.ReadUdpDatagrams(file));
    }

    [Fact]
    public void Read_MalformedBlocks_NameTheOffset()
    {
        var good = new PcapngTestWriter(false).Section().Interface(1).Enhanced(0, 1, PcapngTestWriter.Ethernet(PcapngTestWriter.Udp(Motive, Group, [7, 0, 0, 0]))).ToArray();

        var truncated = good.AsSpan(0, good.Length - 3).ToArray();
        var e = Assert.Throws<InvalidDataException>(() => UdpCapture.ReadUdpDatagrams(truncated));
        Assert.Contains("byte ", e.Message, StringComparison.Ordinal);

        var reader = new PcapngReader(good.AsMemory(0, good.Length - 3));
        while (reader.TryReadNext(out _))
        {
        }
        Assert.NotNull(reader.Error);

        var noSection = good.AsSpan(28).ToArray();
        Assert.Throws<InvalidDataException>(() => UdpCapture.ReadUdpDatagrams(noSection));

        var badInterface = new PcapngTestWriter(false).Section().Enhanced(3, 1, [1, 2, 3]).ToArray();
        var e2 = Assert.Throws<InvalidDataException>(() => UdpCapture.ReadUdpDatagrams(badInterface));
        Assert.Contains("interface 3", e2.Message, StringComparison.Ordinal);
    }
}
