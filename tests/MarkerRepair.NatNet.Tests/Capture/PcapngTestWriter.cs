using System.Buffers.Binary;
using System.Net;

namespace MarkerRepair.NatNet.Tests.Capture;

/// <summary>Writes small pcapng files in either byte order, and builds link-layer frames around UDP payloads.</summary>
internal sealed class PcapngTestWriter(bool bigEndian)
{
    private readonly List<byte> _out = [];

    private void U16(List<byte> b, ushort v)
    {
        var s = new byte[2];
        if (bigEndian)
        {
            BinaryPrimitives.WriteUInt16BigEndian(s, v);
        }
        else
        {
            BinaryPrimitives.WriteUInt16LittleEndian(s, v);
        }
        b.AddRange(s);
    }

    private void U32(List<byte> b, uint v)
    {
        var s = new byte[4];
        if (bigEndian)
        {
            BinaryPrimitives.WriteUInt32BigEndian(s, v);
        }
        else
        {
            BinaryPrimitives.WriteUInt32LittleEndian(s, v);
        }
        b.AddRange(s);
    }

    private void Block(uint type, List<byte> body)
    {
        while (body.Count % 4 != 0)
        {
            body.Add(0);
        }
        var b = new List<byte>();
        U32(b, type);
        U32(b, (uint)(body.Count + 12));
        b.AddRange(body);
        U32(b, (uint)(body.Count + 12));
        _out.AddRange(b);
    }

    public PcapngTestWriter Section()
    {
        var body = new List<byte>();
        U32(body, 0x1A2B3C4D);
        U16(body, 1);
        U16(body, 0);
        body.AddRange(BitConverter.GetBytes(-1L));
        Block(0x0A0D0D0A, body);
        return this;
    }

    public PcapngTestWriter Interface(ushort linkType, byte? tsresol = null, uint snapLength = 0)
    {
        var body = new List<byte>();
        U16(body, linkType);
        U16(body, 0);
        U32(body, snapLength);
        if (tsresol is { } r)
        {
            U16(body, 9);
            U16(body, 1);
            body.AddRange([r, 0, 0, 0]);
            U16(body, 0);
            U16(body, 0);
        }
        Block(1, body);
        return this;
    }

    public PcapngTestWriter Enhanced(uint iface, ulong units, byte[] data)
    {
        var body = new List<byte>();
        U32(body, iface);
        U32(body, (uint)(units >> 32));
        U32(body, (uint)units);
        U32(body, (uint)data.Length);
        U32(body, (uint)data.Length);
        body.AddRange(data);
        Block(6, body);
        return this;
    }

    public PcapngTestWriter Simple(byte[] data)
    {
        var body = new List<byte>();
        U32(body, (uint)data.Length);
        body.AddRange(data);
        Block(3, body);
        return this;
    }

    public PcapngTestWriter Custom(uint type)
    {
        Block(type, [1, 2, 3, 4]);
        return this;
    }

    public byte[] ToArray() => _out.ToArray();

    public static byte[] Udp(IPEndPoint source, IPEndPoint destination, byte[] payload) =>
        [.. Ipv4Header(source.Address, destination.Address, 8 + payload.Length, 0x1234, 0, false), .. UdpHeader(source, destination, payload), .. payload];

    public static byte[] UdpHeader(IPEndPoint source, IPEndPoint destination, byte[] payload)
    {
        var h = new byte[8];
        BinaryPrimitives.WriteUInt16BigEndian(h, (ushort)source.Port);
        BinaryPrimitives.WriteUInt16BigEndian(h.AsSpan(2), (ushort)destination.Port);
        BinaryPrimitives.WriteUInt16BigEndian(h.AsSpan(4), (ushort)(8 + payload.Length));
        return h;
    }

    public static byte[] Ipv4Header(IPAddress source, IPAddress destination, int bodyLength, ushort id, int fragmentOffset, bool moreFragments)
    {
        var h = new byte[20];
        h[0] = 0x45;
        BinaryPrimitives.WriteUInt16BigEndian(h.AsSpan(2), (ushort)(20 + bodyLength));
        BinaryPrimitives.WriteUInt16BigEndian(h.AsSpan(4), id);
        BinaryPrimitives.WriteUInt16BigEndian(h.AsSpan(6), (ushort)((moreFragments ? 0x2000 : 0) | (fragmentOffset / 8)));
        h[8] = 64;
        h[9] = 17;
        source.GetAddressBytes().CopyTo(h, 12);
        destination.GetAddressBytes().CopyTo(h, 16);
        return h;
    }

    public static byte[] Ethernet(byte[] ip, bool vlan = false) =>
        [.. new byte[12], .. (vlan ? new byte[] { 0x81, 0x00, 0x00, 0x05 } : []), 0x08, 0x00, .. ip];

    public static byte[] LinuxCooked(byte[] ip) => [.. new byte[14], 0x08, 0x00, .. ip];

    public static byte[] Loopback(byte[] ip) => [2, 0, 0, 0, .. ip];
}
