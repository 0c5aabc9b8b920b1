using System.Text;
using System.Text.Unicode;

namespace MarkerRepair.Takes.C3d;

/// <summary>Strings in C3D files: space- or NUL-padded bytes, ASCII in practice. Read as UTF-8 when
/// valid, else Latin-1; written as UTF-8.</summary>
internal static class C3dText
{
    /// <summary>Decodes bytes, trimming leading and trailing spaces and NULs.</summary>
    public static string Decode(ReadOnlySpan<byte> bytes)
    {
        var start = 0;
        var end = bytes.Length;
        while (start < end && IsPad(bytes[start]))
        {
            start++;
        }
        while (end > start && IsPad(bytes[end - 1]))
        {
            end--;
        }
        var trimmed = bytes[start..end];
        return Utf8.IsValid(trimmed) ? Encoding.UTF8.GetString(trimmed) : Encoding.Latin1.GetString(trimmed);
    }

    /// <summary>Encodes a string as UTF-8, cut to at most <paramref name="maxBytes"/> bytes.</summary>
    public static byte[] Encode(string text, int maxBytes)
    {
        var bytes = Encoding.UTF8.GetBytes(text);
        return bytes.Length <= maxBytes ? bytes : bytes.AsSpan(0, maxBytes).ToArray();
    }

    private static bool IsPad(byte b) => b is 0 or (byte)' ';
}
