using System.Globalization;
using System.Text;

namespace MarkerRepair.Takes.Io.Text;

/// <summary>Parsing helpers for cells of delimited text held as UTF-8 spans.</summary>
internal static class TextCells
{
    /// <summary>The largest mantissa the fast number paths take (every integer up to it is an exact double).</summary>
    internal const ulong MaxExactMantissa = 1UL << 53;

    /// <summary>The powers of ten that are exact doubles (10^0 .. 10^22).</summary>
    internal static readonly double[] PowersOfTen =
    [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];

    private static readonly NumberFormatInfo DecimalComma = new() { NumberDecimalSeparator = ",", NumberGroupSeparator = "\u00A0" };

    /// <summary>True when the cell holds nothing but spaces or tabs.</summary>
    public static bool IsBlank(ReadOnlySpan<byte> cell) => cell.IndexOfAnyExcept((byte)' ', (byte)'\t') < 0;

    /// <summary>The cell without leading and trailing spaces and tabs.</summary>
    public static ReadOnlySpan<byte> Trim(ReadOnlySpan<byte> cell)
    {
        if (cell.Length > 0 && (IsSpace(cell[0]) || IsSpace(cell[^1])))
        {
            var start = cell.IndexOfAnyExcept((byte)' ', (byte)'\t');
            if (start < 0)
            {
                return default;
            }
            var end = cell.LastIndexOfAnyExcept((byte)' ', (byte)'\t');
            return cell[start..(end + 1)];
        }
        return cell;
    }

    /// <summary>The cell as a string (UTF-8, invalid bytes replaced); doubled quotes of a quoted cell unescaped.</summary>
    public static string ToText(ReadOnlySpan<byte> cell, bool quoted)
    {
        var text = Encoding.UTF8.GetString(cell);
        return quoted && text.Contains("\"\"", StringComparison.Ordinal) ? text.Replace("\"\"", "\"", StringComparison.Ordinal) : text;
    }

    /// <summary>All cells of a record as strings (for header rows; allocates).</summary>
    public static List<string> Split(ReadOnlySpan<byte> line, byte delimiter)
    {
        var cells = new List<string>();
        var cursor = new CellCursor(line, delimiter);
        while (cursor.TryNext(out var cell, out var quoted))
        {
            cells.Add(ToText(cell, quoted));
        }
        return cells;
    }

    /// <summary>A short printable excerpt of a cell for an error message.</summary>
    public static string Excerpt(ReadOnlySpan<byte> cell)
    {
        const int max = 40;
        var text = Encoding.UTF8.GetString(cell.Length > max * 4 ? cell[..(max * 4)] : cell);
        return text.Length > max ? text[..max] + "..." : text;
    }

    /// <summary>Parses an integer (frame numbers); spaces around are allowed.</summary>
    public static bool TryParseInt(ReadOnlySpan<byte> cell, out int value) =>
        int.TryParse(cell, NumberStyles.Integer, CultureInfo.InvariantCulture, out value);

    /// <summary>
    /// Parses a decimal number exactly as <see cref="double.TryParse(ReadOnlySpan{byte}, NumberStyles, IFormatProvider, out double)"/>
    /// with <see cref="NumberStyles.Float"/> and the invariant culture would. A fast path handles plain
    /// "-1234.567890" text (at most 2^53 as mantissa and 22 decimals: one exact division, correctly
    /// rounded); everything else goes to the framework parser. With <paramref name="decimalComma"/>, a
    /// comma is accepted as decimal separator too (spreadsheets saved in such locales).
    /// </summary>
    public static bool TryParseDouble(ReadOnlySpan<byte> cell, bool decimalComma, out double value)
    {
        if (TryParseSimple(cell, decimalComma, out value))
        {
            return true;
        }
        if (double.TryParse(cell, NumberStyles.Float, CultureInfo.InvariantCulture, out value))
        {
            return true;
        }
        return decimalComma && double.TryParse(cell, NumberStyles.Float, DecimalComma, out value);
    }

    private static bool TryParseSimple(ReadOnlySpan<byte> s, bool decimalComma, out double value)
    {
        value = 0;
        var i = 0;
        var negative = false;
        if (s.Length == 0)
        {
            return false;
        }
        if (s[0] == (byte)'-')
        {
            negative = true;
            i = 1;
        }
        else if (s[0] == (byte)'+')
        {
            i = 1;
        }
        ulong mantissa = 0;
        var fractionDigits = 0;
        var digits = 0;
        var seenPoint = false;
        for (; i < s.Length; i++)
        {
            var b = s[i];
            var d = (uint)(b - '0');
            if (d <= 9)
            {
                mantissa = mantissa * 10 + d;
                if (mantissa > MaxExactMantissa)
                {
                    return false;
                }
                digits++;
                if (seenPoint)
                {
                    fractionDigits++;
                }
            }
            else if (!seenPoint && (b == (byte)'.' || (decimalComma && b == (byte)',')))
            {
                seenPoint = true;
            }
            else
            {
                return false;
            }
        }
        if (digits == 0 || fractionDigits >= PowersOfTen.Length)
        {
            return false;
        }
        double v = mantissa;
        if (fractionDigits > 0)
        {
            v /= PowersOfTen[fractionDigits];
        }
        value = negative ? -v : v;
        return true;
    }

    private static bool IsSpace(byte b) => b == (byte)' ' || b == (byte)'\t';
}
