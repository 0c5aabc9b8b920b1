using System.Buffers.Binary;

namespace MarkerRepair.NatNet.Capture;

/// <summary>
/// A small pcapng reader: section header, interface description, enhanced, simple and obsolete packet
/// blocks, in either byte order (per section); other blocks are skipped. Never throws on malformed
/// input: <see cref="TryReadNext"/> returns false and <see cref="Error"/> says why and where.
/// Not thread-safe.
/// </summary>
public sealed class PcapngReader
{
    private const uint SectionHeaderType = 0x0A0D0D0A;
    private const uint InterfaceDescriptionType = 1;
    private const uint ObsoletePacketType = 2;
    private const uint SimplePacketType = 3;
    private const uint EnhancedPacketType = 6;
    private const uint ByteOrderMagic = 0x1A2B3C4D;

    private readonly ReadOnlyMemory<byte> _file;
    private readonly List<InterfaceInfo> _interfaces = [];
    private int _position;
    private bool _bigEndian;
    private bool _inSection;

    /// <summary>Reads from an in-memory pcapng file.</summary>
    public PcapngReader(ReadOnlyMemory<byte> file)
    {
        _file = file;
    }

    /// <summary>Why reading stopped before the end, with the byte offset; null while all is well or at a clean end.</summary>
    public string? Error { get; private set; }

    /// <summary>Reads the next packet; false at the end of the file or on a malformed block (see <see cref="Error"/>).</summary>
    public bool TryReadNext(out PcapngPacket packet)
    {
        packet = default;
        var data = _file.Span;
        while (Error is null && _position < data.Length)
        {
            var blockStart = _position;
            if (data.Length - blockStart < 12)
            {
                return Fail(blockStart, "truncated block header");
            }
            var rawType = BinaryPrimitives.ReadUInt32LittleEndian(data[blockStart..]);
            if (rawType == SectionHeaderType)
            {
                var magic = BinaryPrimitives.ReadUInt32LittleEndian(data[(blockStart + 8)..]);
                if (magic == ByteOrderMagic)
                {
                    _bigEndian = false;
                }
                else if (BinaryPrimitives.ReverseEndianness(magic) == ByteOrderMagic)
                {
                    _bigEndian = true;
                }
                else
                {
                    return Fail(blockStart, "bad byte-order magic in section header");
                }
                _inSection = true;
                _interfaces.Clear();
            }
            else if (!_inSection)
            {
                return Fail(blockStart, "file does not start with a section header block");
            }
            var type = ReadUInt32(data, blockStart);
            var length = ReadUInt32(data, blockStart + 4);
            if (length < 12 || length % 4 != 0 || length > (uint)(data.Length - blockStart))
            {
                return Fail(blockStart, $"bad block length {length}");
            }
            var trailer = ReadUInt32(data, blockStart + (int)length - 4);
            if (trailer != length)
            {
                return Fail(blockStart, $"block length {length} does not match its trailing copy {trailer}");
            }
            _position = blockStart + (int)length;
            var body = data.Slice(blockStart + 8, (int)length - 12);
            switch (type)
            {
                case InterfaceDescriptionType:
                    if (!ReadInterface(body, blockStart))
                    {
                        return false;
                    }
                    break;
                case EnhancedPacketType:
                    return ReadEnhanced(body, blockStart, out packet);
                case SimplePacketType:
                    return ReadSimple(body, blockStart, out packet);
                case ObsoletePacketType:
                    return ReadObsolete(body, blockStart, out packet);
                default:
                    break;
            }
        }
        return false;
    }

    private bool Fail(long offset, string reason)
    {
        Error = $"pcapng: byte {offset}: {reason}";
        return false;
    }

    private uint ReadUInt32(ReadOnlySpan<byte> data, int at) =>
        _bigEndian ? BinaryPrimitives.ReadUInt32BigEndian(data[at..]) : BinaryPrimitives.ReadUInt32LittleEndian(data[at..]);

    private ushort ReadUInt16(ReadOnlySpan<byte> data, int at) =>
        _bigEndian ? BinaryPrimitives.ReadUInt16BigEndian(data[at..]) : BinaryPrimitives.ReadUInt16LittleEndian(data[at..]);

    private bool ReadInterface(ReadOnlySpan<byte> body, int blockStart)
    {
        if (body.Length < 8)
        {
            return Fail(blockStart, "truncated interface description block");
        }
        var linkType = (PcapngLinkType)ReadUInt16(body, 0);
        var snapLength = ReadUInt32(body, 4);
        long unitsPerSecond = 1_000_000;
        long offsetSeconds = 0;
        var at = 8;
        while (at + 4 <= body.Length)
        {
            var code = ReadUInt16(body, at);
            var len = ReadUInt16(body, at + 2);
            at += 4;
            if (code == 0 || at + len > body.Length)
            {
                break;
            }
            if (code == 9 && len >= 1)
            {
                var r = body[at];
                var exponent = r & 0x7F;
                if ((r & 0x80) == 0)
                {
                    unitsPerSecond = exponent <= 18 ? Pow(10, exponent) : 0;
                }
                else
                {
                    unitsPerSecond = exponent <= 62 ? 1L << exponent : 0;
                }
                if (unitsPerSecond == 0)
                {
                    return Fail(blockStart, $"unsupported if_tsresol {r}");
                }
            }
            else if (code == 14 && len >= 8)
            {
                offsetSeconds = _bigEndian ? BinaryPrimitives.ReadInt64BigEndian(body[at..]) : BinaryPrimitives.ReadInt64LittleEndian(body[at..]);
            }
            at += (len + 3) & ~3;
        }
        _interfaces.Add(new InterfaceInfo(linkType, snapLength, unitsPerSecond, offsetSeconds));
        return true;
    }

    private static long Pow(long b, int e)
    {
        long v = 1;
        for (var i = 0; i < e; i++)
        {
            v *= b;
        }
        return v;
    }

    private static DateTimeOffset ToTime(InterfaceInfo iface, ulong units)
    {
        var seconds = (long)(units / (ulong)iface.UnitsPerSecond);
        var remainder = (long)(units % (ulong)iface.UnitsPerSecond);
        var ticks = (long)((decimal)remainder * TimeSpan.TicksPerSecond / iface.UnitsPerSecond);
        seconds += iface.OffsetSeconds;
        const long maxSeconds = 253_402_300_799L - 62_135_596_800L;
        if (seconds < -62_135_596_800L || seconds > maxSeconds)
        {
            return DateTimeOffset.MinValue;
        }
        return DateTimeOffset.FromUnixTimeSeconds(seconds).AddTicks(ticks);
    }

    private bool ReadEnhanced(ReadOnlySpan<byte> body, int blockStart, out PcapngPacket packet)
    {
        packet = default;
        if (body.Length < 20)
        {
            return Fail(blockStart, "truncated enhanced packet block");
        }
        var iface = (int)ReadUInt32(body, 0);
        if ((uint)iface >= (uint)_interfaces.Count)
        {
            return Fail(blockStart, $"enhanced packet block names interface {iface}, only {_interfaces.Count} described");
        }
        var units = ((ulong)ReadUInt32(body, 4) << 32) | ReadUInt32(body, 8);
        var captured = ReadUInt32(body, 12);
        var original = ReadUInt32(body, 16);
        if (captured > (uint)(body.Length - 20))
        {
            return Fail(blockStart, $"captured length {captured} exceeds the block");
        }
        var info = _interfaces[iface];
        var dataOffset = blockStart + 8 + 20;
        packet = new PcapngPacket(iface, info.LinkType, ToTime(info, units), _file.Slice(dataOffset, (int)captured), (int)Math.Min(original, int.MaxValue), blockStart);
        return true;
    }

    private bool ReadSimple(ReadOnlySpan<byte> body, int blockStart, out PcapngPacket packet)
    {
        packet = default;
        if (body.Length < 4 || _interfaces.Count == 0)
        {
            return Fail(blockStart, "simple packet block without interface or truncated");
        }
        var info = _interfaces[0];
        var original = ReadUInt32(body, 0);
        var captured = Math.Min(original, (uint)(body.Length - 4));
        if (info.SnapLength != 0)
        {
            captured = Math.Min(captured, info.SnapLength);
        }
        packet = new PcapngPacket(0, info.LinkType, DateTimeOffset.MinValue, _file.Slice(blockStart + 12, (int)captured), (int)Math.Min(original, int.MaxValue), blockStart);
        return true;
    }

    private bool ReadObsolete(ReadOnlySpan<byte> body, int blockStart, out PcapngPacket packet)
    {
        packet = default;
        if (body.Length < 20)
        {
            return Fail(blockStart, "truncated packet block");
        }
        var iface = ReadUInt16(body, 0);
        if (iface >= _interfaces.Count)
        {
            return Fail(blockStart, $"packet block names interface {iface}, only {_interfaces.Count} described");
        }
        var units = ((ulong)ReadUInt32(body, 4) << 32) | ReadUInt32(body, 8);
        var captured = ReadUInt32(body, 12);
        var original = ReadUInt32(body, 16);
        if (captured > (uint)(body.Length - 20))
        {
            return Fail(blockStart, $"captured length {captured} exceeds the block");
        }
        var info = _interfaces[iface];
        packet = new PcapngPacket(iface, info.LinkType, ToTime(info, units), _file.Slice(blockStart + 28, (int)captured), (int)Math.Min(original, int.MaxValue), blockStart);
        return true;
    }

    private readonly record struct InterfaceInfo(PcapngLinkType LinkType, uint SnapLength, long UnitsPerSecond, long OffsetSeconds);
}
