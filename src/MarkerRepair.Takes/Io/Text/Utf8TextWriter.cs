using System.Globalization;
using System.Text;

namespace MarkerRepair.Takes.Io.Text;

/// <summary>
/// Buffered UTF-8 text output for take writers: numbers are formatted straight into a reused byte
/// buffer (no strings per value). Does not own the stream; <see cref="Flush"/> pushes the buffer out.
/// </summary>
internal sealed class Utf8TextWriter
{
    private const int BufferSize = 1 << 16;
    private const int MaxNumberBytes = 64;
    private const double FastFixedLimit = 1e9;

    private readonly Stream _stream;
    private readonly byte[] _buffer = new byte[BufferSize];
    private int _position;

    /// <summary>Creates the writer.</summary>
    public Utf8TextWriter(Stream stream)
    {
        _stream = stream;
    }

    /// <summary>Writes one byte (an ASCII delimiter or line end).</summary>
    public void WriteByte(byte value)
    {
        if (_position == _buffer.Length)
        {
            FlushBuffer();
        }
        _buffer[_position++] = value;
    }

    /// <summary>Writes UTF-8 bytes as they are.</summary>
    public void WriteBytes(ReadOnlySpan<byte> bytes)
    {
        while (bytes.Length > 0)
        {
            if (_position == _buffer.Length)
            {
                FlushBuffer();
            }
            var n = Math.Min(bytes.Length, _buffer.Length - _position);
            bytes[..n].CopyTo(_buffer.AsSpan(_position));
            _position += n;
            bytes = bytes[n..];
        }
    }

    /// <summary>Writes a string as UTF-8 (header text; allocates only for very long strings).</summary>
    public void WriteText(string text)
    {
        var max = Encoding.UTF8.GetMaxByteCount(text.Length);
        if (max <= _buffer.Length)
        {
            Ensure(max);
            _position += Encoding.UTF8.GetBytes(text, _buffer.AsSpan(_position));
        }
        else
        {
            WriteBytes(Encoding.UTF8.GetBytes(text));
        }
    }

    /// <summary>Writes an integer in invariant form.</summary>
    public void WriteInt(long value)
    {
        Ensure(MaxNumberBytes);
        value.TryFormat(_buffer.AsSpan(_position), out var written, default, CultureInfo.InvariantCulture);
        _position += written;
    }

    /// <summary>Writes a number with a .NET format string in invariant form (header values).</summary>
    public void WriteNumber(double value, string format)
    {
        Ensure(MaxNumberBytes);
        if (!value.TryFormat(_buffer.AsSpan(_position), out var written, format, CultureInfo.InvariantCulture))
        {
            WriteText(value.ToString(format, CultureInfo.InvariantCulture));
            return;
        }
        _position += written;
    }

    /// <summary>Writes a finite number with exactly six decimals ("-12.345678"); see <see cref="WriteFixed(double, int)"/>.</summary>
    public void WriteFixed6(double value) => WriteFixed(value, 6);

    /// <summary>
    /// Writes a finite number with exactly <paramref name="decimals"/> decimals (0 to 9). Below 1e9 in
    /// magnitude the value is scaled by 10^decimals and rounded half away from zero, which equals "F"
    /// formatting except possibly in the last digit for values within a hair of a rounding tie; larger
    /// values use "F" formatting. A result that rounds to zero is written without a sign.
    /// </summary>
    public void WriteFixed(double value, int decimals)
    {
        if ((uint)decimals > 9)
        {
            throw new ArgumentOutOfRangeException(nameof(decimals), decimals, "0 to 9 decimals");
        }
        var magnitude = Math.Abs(value);
        if (!(magnitude < FastFixedLimit))
        {
            WriteNumber(value, decimals switch
            {
                6 => "F6",
                7 => "F7",
                8 => "F8",
                9 => "F9",
                _ => "F" + decimals.ToString(CultureInfo.InvariantCulture),
            });
            return;
        }
        Ensure(MaxNumberBytes + 4);
        var unit = Pow10[decimals];
        var scaled = (long)Math.Round(magnitude * unit, MidpointRounding.AwayFromZero);
        var span = _buffer.AsSpan(_position);
        var p = 0;
        if (value < 0 && scaled != 0)
        {
            span[p++] = (byte)'-';
        }
        var integral = scaled / unit;
        var fraction = scaled - integral * unit;
        integral.TryFormat(span[p..], out var written, default, CultureInfo.InvariantCulture);
        p += written;
        if (decimals == 0)
        {
            _position += p;
            return;
        }
        span[p++] = (byte)'.';
        for (var k = decimals - 1; k >= 0; k--)
        {
            span[p + k] = (byte)('0' + (int)(fraction % 10));
            fraction /= 10;
        }
        _position += p + decimals;
    }

    /// <summary>
    /// Writes a length with <paramref name="decimals"/> fixed decimals, unless the value is exactly a float32
    /// (a C3D-sourced value) that those decimals would not bring back: then the shortest text that does is written, so a
    /// C3D converted to text and back keeps every stored value.
    /// </summary>
    public void WriteLength(double value, int decimals)
    {
        // A computed value is almost never exactly a float32: test that first, the rounding only when it is.
        if (!double.IsFinite(value) || (double)(float)value != value || (float)Math.Round(value, decimals, MidpointRounding.AwayFromZero) == (float)value)
        {
            WriteFixed(value, decimals);
            return;
        }
        var f = (float)value;
        Ensure(MaxNumberBytes);
        if (!f.TryFormat(_buffer.AsSpan(_position), out var written, Math.Abs(f) >= 1e-4f ? "R" : "F15", CultureInfo.InvariantCulture))
        {
            throw new InvalidOperationException("number too long for the write buffer");
        }
        _position += written;
    }

    private static readonly long[] Pow10 = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000, 100_000_000, 1_000_000_000];

    /// <summary>Writes the buffer to the stream and flushes the stream.</summary>
    public void Flush()
    {
        FlushBuffer();
        _stream.Flush();
    }

    private void Ensure(int bytes)
    {
        if (_buffer.Length - _position < bytes)
        {
            FlushBuffer();
        }
    }

    private void FlushBuffer()
    {
        if (_position > 0)
        {
            _stream.Write(_buffer, 0, _position);
            _position = 0;
        }
    }
}
