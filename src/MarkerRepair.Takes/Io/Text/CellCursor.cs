namespace MarkerRepair.Takes.Io.Text;

/// <summary>
/// Walks the cells of one delimited record (CSV or tab-separated) as spans into the line: no
/// allocation. A cell starting with a double quote runs to its closing quote (doubled quotes inside
/// are kept as they are; <see cref="TextCells.ToText"/> unescapes them); anything between the
/// closing quote and the next delimiter is ignored. An empty record has one empty cell.
/// </summary>
internal ref struct CellCursor
{
    private readonly byte _delimiter;
    private ReadOnlySpan<byte> _rest;
    private bool _done;

    /// <summary>Starts before the first cell of <paramref name="line"/>.</summary>
    public CellCursor(ReadOnlySpan<byte> line, byte delimiter)
    {
        _rest = line;
        _delimiter = delimiter;
        _done = false;
    }

    /// <summary>Moves to the next cell. <paramref name="quoted"/> tells whether it was in double quotes
    /// (then <paramref name="cell"/> is the text between them).</summary>
    public bool TryNext(out ReadOnlySpan<byte> cell, out bool quoted)
    {
        if (_done)
        {
            cell = default;
            quoted = false;
            return false;
        }
        if (_rest.Length > 0 && _rest[0] == (byte)'"')
        {
            quoted = true;
            var i = 1;
            while (true)
            {
                var j = _rest[i..].IndexOf((byte)'"');
                if (j < 0)
                {
                    // Unterminated quote: the rest of the record is the cell.
                    cell = _rest[1..];
                    _done = true;
                    return true;
                }
                var close = i + j;
                if (close + 1 < _rest.Length && _rest[close + 1] == (byte)'"')
                {
                    i = close + 2;
                    continue;
                }
                cell = _rest[1..close];
                var after = _rest[(close + 1)..];
                var d = after.IndexOf(_delimiter);
                if (d < 0)
                {
                    _done = true;
                }
                else
                {
                    _rest = after[(d + 1)..];
                }
                return true;
            }
        }
        quoted = false;
        var delimiterAt = _rest.IndexOf(_delimiter);
        if (delimiterAt < 0)
        {
            cell = _rest;
            _done = true;
        }
        else
        {
            cell = _rest[..delimiterAt];
            _rest = _rest[(delimiterAt + 1)..];
        }
        return true;
    }

    /// <summary>
    /// The hot path for data rows: when the next cell is empty or a plain decimal number
    /// ("-1234.567890", at most 2^53 as mantissa and 22 decimals, '.' or with
    /// <paramref name="decimalComma"/> also ',' as separator), parses it in the same pass that finds
    /// its end, moves past it and returns true (<paramref name="value"/> NaN for an empty cell).
    /// The result is the correctly rounded double (one exact division), equal to what
    /// <see cref="double.Parse(string, IFormatProvider)"/> gives. Otherwise consumes nothing and
    /// returns false: call <see cref="TryNext(out ReadOnlySpan{byte}, out bool)"/>.
    /// </summary>
    public bool TryNextNumber(bool decimalComma, out double value)
    {
        value = double.NaN;
        if (_done)
        {
            return false;
        }
        var s = _rest;
        var i = 0;
        if (s.Length == 0)
        {
            _done = true;
            return true;
        }
        if (s[0] == _delimiter)
        {
            _rest = s[1..];
            return true;
        }
        var negative = false;
        if (s[0] == (byte)'-')
        {
            negative = true;
            i = 1;
        }
        ulong mantissa = 0;
        var digits = 0;
        var fractionDigits = -1;
        for (; i < s.Length; i++)
        {
            var b = s[i];
            var d = (uint)(b - '0');
            if (d <= 9)
            {
                mantissa = mantissa * 10 + d;
                digits++;
                if (mantissa > TextCells.MaxExactMantissa)
                {
                    return false;
                }
            }
            else if (b == _delimiter)
            {
                break;
            }
            else if (fractionDigits < 0 && (b == (byte)'.' || (decimalComma && b == (byte)',')))
            {
                fractionDigits = digits;
            }
            else
            {
                return false;
            }
        }
        if (digits == 0)
        {
            return false;
        }
        var decimals = fractionDigits < 0 ? 0 : digits - fractionDigits;
        if (decimals >= TextCells.PowersOfTen.Length)
        {
            return false;
        }
        double v = mantissa;
        if (decimals > 0)
        {
            v /= TextCells.PowersOfTen[decimals];
        }
        value = negative ? -v : v;
        if (i < s.Length)
        {
            _rest = s[(i + 1)..];
        }
        else
        {
            _done = true;
        }
        return true;
    }

    /// <summary>Moves to the next cell, ignoring whether it was quoted.</summary>
    public bool TryNext(out ReadOnlySpan<byte> cell) => TryNext(out cell, out _);
}
