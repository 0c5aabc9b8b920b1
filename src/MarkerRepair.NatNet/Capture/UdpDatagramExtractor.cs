using System.Buffers.Binary;
using System.Net;

namespace MarkerRepair.NatNet.Capture;

/// <summary>
/// Recovers UDP datagrams from link-layer packets: Ethernet (802.1Q tags skipped), Linux cooked v1/v2,
/// BSD/OpenBSD loopback and raw IP; IPv4 (fragments reassembled) and IPv6 (no extension headers).
/// Packets that are not UDP, truncated or malformed are skipped. Not thread-safe.
/// </summary>
public sealed class UdpDatagramExtractor
{
    private const int MaxPendingDatagrams = 64;

    private readonly Dictionary<(uint Source, uint Destination, ushort Id), FragmentSet> _fragments = [];

    /// <summary>Tries to get the UDP datagram carried by <paramref name="packet"/>; false for non-UDP packets and incomplete fragments.</summary>
    public bool TryExtract(in PcapngPacket packet, out CapturedUdpDatagram? datagram)
    {
        datagram = null;
        var data = packet.Data.Span;
        if (!TryFindIp(packet.LinkType, data, out var ipStart))
        {
            return false;
        }
        var ip = data[ipStart..];
        if (ip.Length < 1)
        {
            return false;
        }
        return (ip[0] >> 4) switch
        {
            4 => TryIpv4(packet, packet.Data[ipStart..], out datagram),
            6 => TryIpv6(packet, packet.Data[ipStart..], out datagram),
            _ => false,
        };
    }

    private static bool TryFindIp(PcapngLinkType linkType, ReadOnlySpan<byte> data, out int ipStart)
    {
        ipStart = 0;
        switch (linkType)
        {
            case PcapngLinkType.Ethernet:
            {
                var at = 12;
                while (true)
                {
                    if (data.Length < at + 2)
                    {
                        return false;
                    }
                    var etherType = BinaryPrimitives.ReadUInt16BigEndian(data[at..]);
                    if (etherType is 0x8100 or 0x88A8)
                    {
                        at += 4;
                        continue;
                    }
                    ipStart = at + 2;
                    return etherType is 0x0800 or 0x86DD;
                }
            }
            case PcapngLinkType.LinuxSll:
                if (data.Length < 16)
                {
                    return false;
                }
                ipStart = 16;
                return BinaryPrimitives.ReadUInt16BigEndian(data[14..]) is 0x0800 or 0x86DD;
            case PcapngLinkType.LinuxSll2:
                if (data.Length < 20)
                {
                    return false;
                }
                ipStart = 20;
                return BinaryPrimitives.ReadUInt16BigEndian(data) is 0x0800 or 0x86DD;
            case PcapngLinkType.Null:
            case PcapngLinkType.Loop:
                if (data.Length < 4)
                {
                    return false;
                }
                ipStart = 4;
                var family = linkType == PcapngLinkType.Loop || data[0] == 0
                    ? BinaryPrimitives.ReadUInt32BigEndian(data)
                    : BinaryPrimitives.ReadUInt32LittleEndian(data);
                return family is 2 or 24 or 28 or 30;
            case PcapngLinkType.Raw:
            case PcapngLinkType.Ipv4:
            case PcapngLinkType.Ipv6:
                return true;
            default:
                return false;
        }
    }

    private bool TryIpv4(in PcapngPacket packet, ReadOnlyMemory<byte> ipMemory, out CapturedUdpDatagram? datagram)
    {
        datagram = null;
        var ip = ipMemory.Span;
        if (ip.Length < 20)
        {
            return false;
        }
        var headerLength = (ip[0] & 0x0F) * 4;
        int totalLength = BinaryPrimitives.ReadUInt16BigEndian(ip[2..]);
        if (headerLength < 20 || totalLength < headerLength || totalLength > ip.Length || ip[9] != 17)
        {
            return false;
        }
        var id = BinaryPrimitives.ReadUInt16BigEndian(ip[4..]);
        var flagsOffset = BinaryPrimitives.ReadUInt16BigEndian(ip[6..]);
        var moreFragments = (flagsOffset & 0x2000) != 0;
        var fragmentOffset = (flagsOffset & 0x1FFF) * 8;
        var source = BinaryPrimitives.ReadUInt32BigEndian(ip[12..]);
        var destination = BinaryPrimitives.ReadUInt32BigEndian(ip[16..]);
        var sourceAddress = new IPAddress(ip.Slice(12, 4));
        var destinationAddress = new IPAddress(ip.Slice(16, 4));
        var body = ipMemory.Slice(headerLength, totalLength - headerLength);
        if (!moreFragments && fragmentOffset == 0)
        {
            return TryUdp(packet, sourceAddress, destinationAddress, body, out datagram);
        }
        var key = (source, destination, id);
        if (!_fragments.TryGetValue(key, out var set))
        {
            if (_fragments.Count >= MaxPendingDatagrams)
            {
                _fragments.Clear();
            }
            set = new FragmentSet();
            _fragments[key] = set;
        }
        if (!set.Add(fragmentOffset, body.Span, moreFragments))
        {
            _fragments.Remove(key);
            return false;
        }
        if (!set.IsComplete)
        {
            return false;
        }
        _fragments.Remove(key);
        return TryUdp(packet, sourceAddress, destinationAddress, set.Assemble(), out datagram);
    }

    private static bool TryIpv6(in PcapngPacket packet, ReadOnlyMemory<byte> ipMemory, out CapturedUdpDatagram? datagram)
    {
        datagram = null;
        var ip = ipMemory.Span;
        if (ip.Length < 40 || ip[6] != 17)
        {
            return false;
        }
        int payloadLength = BinaryPrimitives.ReadUInt16BigEndian(ip[4..]);
        if (payloadLength > ip.Length - 40)
        {
            return false;
        }
        return TryUdp(packet, new IPAddress(ip.Slice(8, 16)), new IPAddress(ip.Slice(24, 16)), ipMemory.Slice(40, payloadLength), out datagram);
    }

    private static bool TryUdp(in PcapngPacket packet, IPAddress source, IPAddress destination, ReadOnlyMemory<byte> udpMemory, out CapturedUdpDatagram? datagram)
    {
        datagram = null;
        var udp = udpMemory.Span;
        if (udp.Length < 8)
        {
            return false;
        }
        int length = BinaryPrimitives.ReadUInt16BigEndian(udp[4..]);
        if (length < 8 || length > udp.Length)
        {
            return false;
        }
        var sourcePort = BinaryPrimitives.ReadUInt16BigEndian(udp);
        var destinationPort = BinaryPrimitives.ReadUInt16BigEndian(udp[2..]);
        datagram = new CapturedUdpDatagram(
            packet.Timestamp,
            new IPEndPoint(source, sourcePort),
            new IPEndPoint(destination, destinationPort),
            udpMemory.Slice(8, length - 8),
            packet.BlockOffset);
        return true;
    }

    /// <summary>The fragments of one IPv4 datagram.</summary>
    private sealed class FragmentSet
    {
        private readonly List<(int Offset, byte[] Data)> _parts = [];
        private int _totalLength = -1;
        private int _bytes;

        public bool IsComplete
        {
            get
            {
                if (_totalLength < 0)
                {
                    return false;
                }
                _parts.Sort(static (a, b) => a.Offset.CompareTo(b.Offset));
                var next = 0;
                foreach (var (offset, data) in _parts)
                {
                    if (offset > next)
                    {
                        return false;
                    }
                    next = Math.Max(next, offset + data.Length);
                }
                return next >= _totalLength;
            }
        }

        public bool Add(int offset, ReadOnlySpan<byte> data, bool moreFragments)
        {
            if (offset + data.Length > 65535 || _bytes + data.Length > 2 * 65535)
            {
                return false;
            }
            _parts.Add((offset, data.ToArray()));
            _bytes += data.Length;
            if (!moreFragments)
            {
                _totalLength = offset + data.Length;
            }
            return true;
        }

        public byte[] Assemble()
        {
            var buffer = new byte[_totalLength];
            foreach (var (offset, data) in _parts)
            {
                var n = Math.Min(data.Length, _totalLength - offset);
                if (n > 0)
                {
                    data.AsSpan(0, n).CopyTo(buffer.AsSpan(offset));
                }
            }
            return buffer;
        }
    }
}
