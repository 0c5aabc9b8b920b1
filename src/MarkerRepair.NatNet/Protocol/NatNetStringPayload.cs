namespace MarkerRepair.NatNet.Protocol;

/// <summary>Reads a payload that is one NUL-terminated string (requests, responses, message strings).</summary>
internal static class NatNetStringPayload
{
    /// <summary>True when the payload is valid UTF-8 with exactly one NUL, at its end.</summary>
    public static bool IsPlainString(ReadOnlySpan<byte> payload) =>
        payload.Length > 0 && payload.IndexOf((byte)0) == payload.Length - 1 && System.Text.Unicode.Utf8.IsValid(payload);

    public static string Read(ReadOnlySpan<byte> payload, out int consumed)
    {
        var nul = payload.IndexOf((byte)0);
        if (nul < 0)
        {
            consumed = payload.Length;
            return NatNetText.Decode(payload);
        }
        consumed = nul + 1;
        return NatNetText.Decode(payload[..nul]);
    }
}
