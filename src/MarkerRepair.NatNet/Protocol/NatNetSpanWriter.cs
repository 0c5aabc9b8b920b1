using System.Buffers.Binary;
using System.Numerics;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// Little-endian writer of one whole packet (header then payload) into a caller's span, with a
/// sticky error. Space is checked before every write; running past <see cref="NatNetLimits.MaxPayloadBytes"/>
/// is reported as <see cref="NatNetWriteStatus.PayloadTooLarge"/>, never truncated.
/// </summary>
internal ref struct NatNetSpanWriter
{
    private readonly Span<byte> _buffer;
    private int _position;
    private NatNetWriteStatus _status;
    private string? _field;

    public NatNetSpanWriter(Span<byte> destination, NatNetMessageId messageId)
    {
        _buffer = destination;
        _position = 0;
        _status = NatNetWriteStatus.Ok;
        _field = null;
        if (destination.Length < NatNetLimits.HeaderBytes)
        {
            Fail(NatNetWriteStatus.DestinationTooSmall, "Header");
            return;
        }
        BinaryPrimitives.WriteUInt16LittleEndian(destination, (ushort)messageId);
        BinaryPrimitives.WriteUInt16LittleEndian(destination[2..], 0);
        _position = NatNetLimits.HeaderBytes;
    }

    public readonly int Position => _position;

    public readonly int PayloadPosition => _position - NatNetLimits.HeaderBytes;

    public readonly bool Failed => _status != NatNetWriteStatus.Ok;

    public void Fail(NatNetWriteStatus status, string field)
    {
        if (_status == NatNetWriteStatus.Ok)
        {
            _status = status;
            _field = field;
        }
    }

    /// <summary>Completes the packet: patches the payload size into the header and returns the result.</summary>
    public NatNetWriteResult Finish()
    {
        if (_status == NatNetWriteStatus.Ok)
        {
            var payload = _position - NatNetLimits.HeaderBytes;
            if (payload > NatNetLimits.MaxPayloadBytes)
            {
                Fail(NatNetWriteStatus.PayloadTooLarge, "Payload");
            }
            else
            {
                BinaryPrimitives.WriteUInt16LittleEndian(_buffer[2..], (ushort)payload);
                return new NatNetWriteResult(NatNetWriteStatus.Ok, _position, null);
            }
        }
        return new NatNetWriteResult(_status, 0, _field);
    }

    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    private bool Ensure(int bytes, string field)
    {
        if (_status != NatNetWriteStatus.Ok)
        {
            return false;
        }
        if (_buffer.Length - _position < bytes)
        {
            var payloadAfter = (long)_position + bytes - NatNetLimits.HeaderBytes;
            Fail(payloadAfter > NatNetLimits.MaxPayloadBytes ? NatNetWriteStatus.PayloadTooLarge : NatNetWriteStatus.DestinationTooSmall, field);
            return false;
        }
        return true;
    }

    public void WriteByte(byte value, string field)
    {
        if (Ensure(1, field))
        {
            _buffer[_position++] = value;
        }
    }

    public void WriteInt16(short value, string field)
    {
        if (Ensure(2, field))
        {
            BinaryPrimitives.WriteInt16LittleEndian(_buffer[_position..], value);
            _position += 2;
        }
    }

    public void WriteUInt16(ushort value, string field)
    {
        if (Ensure(2, field))
        {
            BinaryPrimitives.WriteUInt16LittleEndian(_buffer[_position..], value);
            _position += 2;
        }
    }

    public void WriteInt32(int value, string field)
    {
        if (Ensure(4, field))
        {
            BinaryPrimitives.WriteInt32LittleEndian(_buffer[_position..], value);
            _position += 4;
        }
    }

    public void WriteUInt32(uint value, string field)
    {
        if (Ensure(4, field))
        {
            BinaryPrimitives.WriteUInt32LittleEndian(_buffer[_position..], value);
            _position += 4;
        }
    }

    public void WriteInt64(long value, string field)
    {
        if (Ensure(8, field))
        {
            BinaryPrimitives.WriteInt64LittleEndian(_buffer[_position..], value);
            _position += 8;
        }
    }

    public void WriteSingle(float value, string field)
    {
        if (Ensure(4, field))
        {
            BinaryPrimitives.WriteSingleLittleEndian(_buffer[_position..], value);
            _position += 4;
        }
    }

    public void WriteDouble(double value, string field)
    {
        if (Ensure(8, field))
        {
            BinaryPrimitives.WriteDoubleLittleEndian(_buffer[_position..], value);
            _position += 8;
        }
    }

    public void WriteVector3(Vector3 value, string field)
    {
        if (Ensure(12, field))
        {
            var s = _buffer[_position..];
            if (BitConverter.IsLittleEndian)
            {
                MemoryMarshal.Write(s, in value);
                _position += 12;
                return;
            }
            BinaryPrimitives.WriteSingleLittleEndian(s, value.X);
            BinaryPrimitives.WriteSingleLittleEndian(s[4..], value.Y);
            BinaryPrimitives.WriteSingleLittleEndian(s[8..], value.Z);
            _position += 12;
        }
    }

    public void WriteQuaternion(Quaternion value, string field)
    {
        if (Ensure(16, field))
        {
            var s = _buffer[_position..];
            if (BitConverter.IsLittleEndian)
            {
                MemoryMarshal.Write(s, in value);
                _position += 16;
                return;
            }
            BinaryPrimitives.WriteSingleLittleEndian(s, value.X);
            BinaryPrimitives.WriteSingleLittleEndian(s[4..], value.Y);
            BinaryPrimitives.WriteSingleLittleEndian(s[8..], value.Z);
            BinaryPrimitives.WriteSingleLittleEndian(s[12..], value.W);
            _position += 16;
        }
    }

    /// <summary>Writes packed float32 triples (one bounds check for all).</summary>
    public void WriteVector3s(ReadOnlySpan<Vector3> values, string field)
    {
        if (!BitConverter.IsLittleEndian)
        {
            foreach (var v in values)
            {
                WriteVector3(v, field);
            }
            return;
        }
        var bytes = MemoryMarshal.AsBytes(values);
        if (Ensure(bytes.Length, field))
        {
            bytes.CopyTo(_buffer[_position..]);
            _position += bytes.Length;
        }
    }

    public void WriteVersion(NatNetVersion value, string field)
    {
        if (Ensure(4, field))
        {
            value.CopyTo(_buffer[_position..]);
            _position += 4;
        }
    }

    public void WriteBytes(scoped ReadOnlySpan<byte> value, string field)
    {
        if (Ensure(value.Length, field))
        {
            value.CopyTo(_buffer[_position..]);
            _position += value.Length;
        }
    }

    public void WriteZeros(int count, string field)
    {
        if (Ensure(count, field))
        {
            _buffer.Slice(_position, count).Clear();
            _position += count;
        }
    }

    /// <summary>Writes a string as UTF-8 followed by a NUL; a string holding a NUL is an invalid value.</summary>
    public void WriteCString(string? value, string field)
    {
        if (_status != NatNetWriteStatus.Ok)
        {
            return;
        }
        value ??= string.Empty;
        if (value.Contains('\0', StringComparison.Ordinal))
        {
            Fail(NatNetWriteStatus.InvalidValue, field);
            return;
        }
        var byteCount = NatNetText.Utf8.GetByteCount(value);
        if (Ensure(byteCount + 1, field))
        {
            NatNetText.Utf8.GetBytes(value, _buffer.Slice(_position, byteCount));
            _position += byteCount;
            _buffer[_position++] = 0;
        }
    }

    /// <summary>Writes a string into a fixed NUL-terminated field of <paramref name="size"/> bytes, zero-padded.</summary>
    public void WriteFixedCString(string? value, int size, string field)
    {
        if (_status != NatNetWriteStatus.Ok)
        {
            return;
        }
        value ??= string.Empty;
        var byteCount = NatNetText.Utf8.GetByteCount(value);
        if (byteCount >= size || value.Contains('\0', StringComparison.Ordinal))
        {
            Fail(NatNetWriteStatus.InvalidValue, field);
            return;
        }
        if (Ensure(size, field))
        {
            var block = _buffer.Slice(_position, size);
            block.Clear();
            NatNetText.Utf8.GetBytes(value, block);
            _position += size;
        }
    }

    /// <summary>Reserves an int32 to be patched later (4.1+ section byte counts); returns its position.</summary>
    public int ReserveInt32(string field)
    {
        var at = _position;
        WriteInt32(0, field);
        return at;
    }

    /// <summary>Patches a reserved int32 with the number of bytes written since just after it.</summary>
    public void PatchByteCountSince(int reservedAt)
    {
        if (_status == NatNetWriteStatus.Ok)
        {
            BinaryPrimitives.WriteInt32LittleEndian(_buffer[reservedAt..], _position - reservedAt - 4);
        }
    }
}
