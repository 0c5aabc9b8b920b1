using System.Text;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>UTF-8 helpers for NatNet strings: decoding, and comparing wire bytes with a cached string without allocating.</summary>
internal static class NatNetText
{
    /// <summary>UTF-8 that replaces invalid bytes instead of throwing.</summary>
    public static readonly UTF8Encoding Utf8 = new(encoderShouldEmitUTF8Identifier: false, throwOnInvalidBytes: false);

    public static string Decode(ReadOnlySpan<byte> bytes) => bytes.IsEmpty ? string.Empty : Utf8.GetString(bytes);

    /// <summary>True when <paramref name="utf8"/> decodes to exactly <paramref name="text"/>; allocates nothing.</summary>
    public static bool EqualsString(ReadOnlySpan<byte> utf8, string? text)
    {
        if (text is null)
        {
            return false;
        }
        if (Ascii.Equals(utf8, text))
        {
            return true;
        }
        if (Ascii.IsValid(utf8) || utf8.Length > 1024)
        {
            return false;
        }
        Span<char> chars = stackalloc char[utf8.Length];
        var n = Utf8.GetChars(utf8, chars);
        return chars[..n].SequenceEqual(text);
    }

    /// <summary>Returns <paramref name="cached"/> when it equals the bytes, otherwise a newly decoded string.</summary>
    public static string Reuse(ReadOnlySpan<byte> utf8, string? cached) =>
        EqualsString(utf8, cached) ? cached! : Decode(utf8);
}
