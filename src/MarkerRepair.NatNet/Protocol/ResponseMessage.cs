namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_RESPONSE (3): a NUL-terminated string, a 4-byte value (int32 or float32 bits), or other bytes.
/// A 4-byte payload is read as a value unless it is exactly three printable ASCII characters and a NUL;
/// a caller that knows which it asked for can read <see cref="Value"/>/<see cref="ValueAsSingle"/> or
/// <see cref="Text"/> regardless. A decoded response keeps its exact bytes in <see cref="RawPayload"/>, so
/// a relay re-encodes it unchanged.
/// </summary>
public sealed record ResponseMessage : INatNetMessage
{
    private ResponseMessage(NatNetResponseKind kind, string text, int value, ReadOnlyMemory<byte> raw)
    {
        Kind = kind;
        Text = text;
        Value = value;
        RawPayload = raw;
    }

    /// <summary>Text, 4-byte value or binary.</summary>
    public NatNetResponseKind Kind { get; }

    /// <summary>The text (for other kinds: the bytes before the first NUL, decoded).</summary>
    public string Text { get; }

    /// <summary>The 4-byte value as int32 (0 unless <see cref="Kind"/> is <see cref="NatNetResponseKind.Value"/>).</summary>
    public int Value { get; }

    /// <summary>The 4-byte value as float32 (e.g. the frame rate in Hz).</summary>
    public float ValueAsSingle => BitConverter.Int32BitsToSingle(Value);

    /// <summary>The exact payload of a decoded response (written verbatim); empty for responses built with the factories.</summary>
    public ReadOnlyMemory<byte> RawPayload { get; }

    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.Response;

    /// <summary>A text response.</summary>
    public static ResponseMessage FromText(string text) => new(NatNetResponseKind.Text, text ?? string.Empty, 0, default);

    /// <summary>A 4-byte int32 response.</summary>
    public static ResponseMessage FromInt32(int value) => new(NatNetResponseKind.Value, string.Empty, value, default);

    /// <summary>A 4-byte float32 response.</summary>
    public static ResponseMessage FromSingle(float value) => FromInt32(BitConverter.SingleToInt32Bits(value));

    /// <summary>Reads the payload (header already removed); every byte is consumed.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out ResponseMessage value, out int consumed)
    {
        _ = version;
        consumed = payload.Length;
        var raw = payload.ToArray();
        if (payload.Length == 4 && !IsShortText(payload))
        {
            value = new ResponseMessage(NatNetResponseKind.Value, string.Empty, System.Buffers.Binary.BinaryPrimitives.ReadInt32LittleEndian(payload), raw);
            return NatNetReadResult.Success;
        }
        var text = NatNetStringPayload.Read(payload, out _);
        var nul = payload.IndexOf((byte)0);
        var kind = nul < 0 || nul == payload.Length - 1 ? NatNetResponseKind.Text : NatNetResponseKind.Binary;
        value = new ResponseMessage(kind, text, 0, raw);
        return NatNetReadResult.Success;
    }

    private static bool IsShortText(ReadOnlySpan<byte> four)
    {
        if (four[3] != 0)
        {
            return false;
        }
        for (var i = 0; i < 3; i++)
        {
            if (four[i] is < 0x20 or > 0x7E)
            {
                return false;
            }
        }
        return true;
    }

    /// <inheritdoc />
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        if (!RawPayload.IsEmpty)
        {
            writer.WriteBytes(RawPayload.Span, "Response.RawPayload");
        }
        else if (Kind == NatNetResponseKind.Value)
        {
            writer.WriteInt32(Value, "Response.Value");
        }
        else
        {
            writer.WriteCString(Text, "Response.Text");
        }
        return writer.Finish();
    }
}
