using System.Buffers.Binary;
using System.Numerics;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// Little-endian cursor over a payload with a sticky error: every read checks the bounds before it
/// happens; after the first failure every read returns a default value and the first reason is kept.
/// Counts are validated against the remaining bytes before the caller loops or allocates.
/// </summary>
internal ref struct NatNetSpanReader
{
    private readonly ReadOnlySpan<byte> _data;
    private int _position;
    private NatNetReadStatus _status;
    private string? _field;
    private int _errorOffset;

    public NatNetSpanReader(ReadOnlySpan<byte> data)
    {
        _data = data;
        _position = 0;
        _status = NatNetReadStatus.Ok;
        _field = null;
        _errorOffset = 0;
    }

    public readonly int Position => _position;

    public readonly int Length => _data.Length;

    public readonly int Remaining => _data.Length - _position;

    public readonly bool Failed => _status != NatNetReadStatus.Ok;

    public readonly NatNetReadResult Result => _status == NatNetReadStatus.Ok
        ? NatNetReadResult.Success
        : new NatNetReadResult(_status, _field, _errorOffset);

    public void Fail(NatNetReadStatus status, string field) => Fail(status, field, _position);

    public void Fail(NatNetReadStatus status, string field, int offset)
    {
        if (_status == NatNetReadStatus.Ok)
        {
            _status = status;
            _field = field;
            _errorOffset = offset;
        }
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private bool Need(int bytes, string field)
    {
        if (_status != NatNetReadStatus.Ok)
        {
            return false;
        }
        if (_data.Length - _position < bytes)
        {
            Fail(NatNetReadStatus.Truncated, field);
            return false;
        }
        return true;
    }

    public byte ReadByte(string field)
    {
        if (!Need(1, field))
        {
            return 0;
        }
        return _data[_position++];
    }

    public short ReadInt16(string field)
    {
        if (!Need(2, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadInt16LittleEndian(_data.Slice(_position, 2));
        _position += 2;
        return v;
    }

    public ushort ReadUInt16(string field)
    {
        if (!Need(2, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadUInt16LittleEndian(_data.Slice(_position, 2));
        _position += 2;
        return v;
    }

    public int ReadInt32(string field)
    {
        if (!Need(4, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadInt32LittleEndian(_data.Slice(_position, 4));
        _position += 4;
        return v;
    }

    public uint ReadUInt32(string field)
    {
        if (!Need(4, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadUInt32LittleEndian(_data.Slice(_position, 4));
        _position += 4;
        return v;
    }

    public long ReadInt64(string field)
    {
        if (!Need(8, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadInt64LittleEndian(_data.Slice(_position, 8));
        _position += 8;
        return v;
    }

    public float ReadSingle(string field)
    {
        if (!Need(4, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadSingleLittleEndian(_data.Slice(_position, 4));
        _position += 4;
        return v;
    }

    public double ReadDouble(string field)
    {
        if (!Need(8, field))
        {
            return 0;
        }
        var v = BinaryPrimitives.ReadDoubleLittleEndian(_data.Slice(_position, 8));
        _position += 8;
        return v;
    }

    public Vector3 ReadVector3(string field)
    {
        if (!Need(12, field))
        {
            return default;
        }
        var s = _data.Slice(_position, 12);
        _position += 12;
        if (BitConverter.IsLittleEndian)
        {
            return MemoryMarshal.Read<Vector3>(s);
        }
        return new Vector3(
            BinaryPrimitives.ReadSingleLittleEndian(s),
            BinaryPrimitives.ReadSingleLittleEndian(s[4..]),
            BinaryPrimitives.ReadSingleLittleEndian(s[8..]));
    }

    /// <summary>Reads <paramref name="destination"/>.Length packed float32 triples (one bounds check for all).</summary>
    public void ReadVector3s(Span<Vector3> destination, string field)
    {
        var bytes = destination.Length * 12;
        if (!Need(bytes, field))
        {
            return;
        }
        var s = _data.Slice(_position, bytes);
        _position += bytes;
        if (BitConverter.IsLittleEndian)
        {
            MemoryMarshal.Cast<byte, Vector3>(s).CopyTo(destination);
            return;
        }
        for (var i = 0; i < destination.Length; i++)
        {
            var t = s.Slice(i * 12, 12);
            destination[i] = new Vector3(
                BinaryPrimitives.ReadSingleLittleEndian(t),
                BinaryPrimitives.ReadSingleLittleEndian(t[4..]),
                BinaryPrimitives.ReadSingleLittleEndian(t[8..]));
        }
    }

    public Quaternion ReadQuaternion(string field)
    {
        if (!Need(16, field))
        {
            return default;
        }
        var s = _data.Slice(_position, 16);
        _position += 16;
        if (BitConverter.IsLittleEndian)
        {
            return MemoryMarshal.Read<Quaternion>(s);
        }
        return new Quaternion(
            BinaryPrimitives.ReadSingleLittleEndian(s),
            BinaryPrimitives.ReadSingleLittleEndian(s[4..]),
            BinaryPrimitives.ReadSingleLittleEndian(s[8..]),
            BinaryPrimitives.ReadSingleLittleEndian(s[12..]));
    }

    public NatNetVersion ReadVersion(string field)
    {
        if (!Need(4, field))
        {
            return default;
        }
        var v = NatNetVersion.FromBytes(_data.Slice(_position, 4));
        _position += 4;
        return v;
    }

    public ReadOnlySpan<byte> ReadBytes(int count, string field)
    {
        if (count < 0)
        {
            Fail(NatNetReadStatus.InvalidCount, field);
            return default;
        }
        if (!Need(count, field))
        {
            return default;
        }
        var s = _data.Slice(_position, count);
        _position += count;
        return s;
    }

    public void Skip(int count, string field) => ReadBytes(count, field);

    /// <summary>
    /// Reads an int32 count and checks that <paramref name="minBytesPerItem"/> times it fits in the
    /// remaining bytes (so a lying count is rejected before anything is allocated or looped).
    /// </summary>
    public int ReadCount(string field, int minBytesPerItem)
    {
        var at = _position;
        var count = ReadInt32(field);
        if (_status != NatNetReadStatus.Ok)
        {
            return 0;
        }
        if (count < 0 || (long)count * minBytesPerItem > _data.Length - _position)
        {
            Fail(NatNetReadStatus.InvalidCount, field, at);
            return 0;
        }
        return count;
    }

    /// <summary>Reads a NUL-terminated string; returns its bytes without the NUL and consumes the NUL.</summary>
    public ReadOnlySpan<byte> ReadCString(string field)
    {
        if (_status != NatNetReadStatus.Ok)
        {
            return default;
        }
        var rest = _data[_position..];
        var nul = rest.IndexOf((byte)0);
        if (nul < 0)
        {
            Fail(NatNetReadStatus.Truncated, field);
            return default;
        }
        _position += nul + 1;
        return rest[..nul];
    }

    /// <summary>Reads a fixed-size NUL-terminated field; bytes after the NUL are ignored (Motive does not zero them).</summary>
    public ReadOnlySpan<byte> ReadFixedCString(int size, string field)
    {
        var block = ReadBytes(size, field);
        if (_status != NatNetReadStatus.Ok)
        {
            return default;
        }
        var nul = block.IndexOf((byte)0);
        if (nul < 0)
        {
            Fail(NatNetReadStatus.InvalidValue, field, _position - size);
            return default;
        }
        return block[..nul];
    }

    /// <summary>Reads a NUL-terminated string and decodes it (allocates; model definitions and commands only).</summary>
    public string ReadString(string field)
    {
        var bytes = ReadCString(field);
        return _status == NatNetReadStatus.Ok ? NatNetText.Decode(bytes) : string.Empty;
    }
}
