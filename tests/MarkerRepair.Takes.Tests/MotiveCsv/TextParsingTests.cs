using System.Globalization;
using System.Text;
using FsCheck.Xunit;
using MarkerRepair.Takes.Io.Text;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

public sealed class TextParsingTests
{
    /// <summary>A stream that hands out at most <c>chunk</c> bytes per read, to cross every buffer boundary.</summary>
    private sealed class TrickleStream(byte[] data, int chunk) : MemoryStream(data)
    {
        public override int Read(byte[] buffer, int offset, int count) => base.Read(buffer, offset, Math.Min(count, chunk));

        public override bool CanSeek => false;
    }

    private static List<(int Line, string Text)> Lines(byte[] bytes, int chunk, bool quoted = true)
    {
        var reader = new Utf8LineReader(new TrickleStream(bytes, chunk), quoted, bufferSize: 16);
        var result = new List<(int, string)>();
        while (reader.TryReadLine(out var line))
        {
            result.Add((reader.LineNumber, Encoding.UTF8.GetString(line)));
        }
        return result;
    }

    [Theory]
    [InlineData(1)]
    [InlineData(2)]
    [InlineData(3)]
    [InlineData(7)]
    [InlineData(4096)]
    public void LineReader_MixedLineEndsBomAndQuotedBreaks_AcrossAnyChunking(int chunk)
    {
        var text = "a,b\r\n\"x\r\ny\",z\nlong line that is longer than the sixteen byte buffer\rlast";
        var bytes = new byte[] { 0xEF, 0xBB, 0xBF }.Concat(Encoding.UTF8.GetBytes(text)).ToArray();

        var lines = Lines(bytes, chunk);

        Assert.Equal(
            [(1, "a,b"), (2, "\"x\r\ny\",z"), (4, "long line that is longer than the sixteen byte buffer"), (5, "last")],
            lines);
    }

    [Fact]
    public void LineReader_TabSeparatedMode_IgnoresQuotes()
    {
        var lines = Lines(Encoding.UTF8.GetBytes("a\"b\nc\n"), 5, quoted: false);

        Assert.Equal([(1, "a\"b"), (2, "c")], lines);
    }

    [Fact]
    public void LineReader_TwoByteFileWithoutBom_Reads()
    {
        Assert.Equal([(1, "ab")], Lines(Encoding.UTF8.GetBytes("ab"), 1));
    }

    [Fact]
    public void CellCursor_SplitsQuotedAndEmptyCells()
    {
        var cells = TextCells.Split(Encoding.UTF8.GetBytes("\"a, \"\"b\"\"\",,c,\"\","), (byte)',');

        Assert.Equal(["a, \"b\"", "", "c", "", ""], cells);
    }

    [Theory]
    [InlineData("2659.741943")]
    [InlineData("-830.793884")]
    [InlineData("0.000000")]
    [InlineData("-0.000001")]
    [InlineData("9007199254740993")] // 2^53 + 1: beyond the fast path
    [InlineData("1.5e3")]
    [InlineData(" 12.5 ")]
    [InlineData("+4")]
    [InlineData(".5")]
    [InlineData("5.")]
    [InlineData("0.1234567890123456789012")]
    public void Numbers_ParseExactlyLikeTheFramework(string text)
    {
        var expected = double.Parse(text, NumberStyles.Float, CultureInfo.InvariantCulture);
        var bytes = Encoding.UTF8.GetBytes(text);

        Assert.True(TextCells.TryParseDouble(bytes, decimalComma: false, out var a));
        var cursor = new CellCursor(bytes, (byte)',');
        var fast = cursor.TryNextNumber(false, out var b);
        if (!fast)
        {
            Assert.True(cursor.TryNext(out var cell));
            Assert.True(TextCells.TryParseDouble(cell, false, out b));
        }

        Assert.Equal(BitConverter.DoubleToInt64Bits(expected), BitConverter.DoubleToInt64Bits(a));
        Assert.Equal(BitConverter.DoubleToInt64Bits(expected), BitConverter.DoubleToInt64Bits(b));
    }

    [Theory]
    [InlineData("abc")]
    [InlineData("1.2.3")]
    [InlineData("-")]
    [InlineData("12,5")]
    [InlineData("")]
    public void Numbers_RejectNonNumbers(string text)
    {
        Assert.False(TextCells.TryParseDouble(Encoding.UTF8.GetBytes(text), decimalComma: false, out _));
    }

    [Property(MaxTest = 300)]
    public void Numbers_RandomSixDecimalText_FastPathEqualsFramework(int seed)
    {
        var rng = new Random(seed);
        var sb = new StringBuilder();
        for (var i = 0; i < 20; i++)
        {
            var value = (rng.NextDouble() - 0.5) * Math.Pow(10, rng.Next(-3, 9));
            sb.Append(value.ToString(rng.Next(3) == 0 ? "R" : "F" + rng.Next(0, 10), CultureInfo.InvariantCulture)).Append(',');
        }
        var line = Encoding.UTF8.GetBytes(sb.ToString());
        var texts = sb.ToString().Split(',');

        var cursor = new CellCursor(line, (byte)',');
        for (var i = 0; i < 20; i++)
        {
            if (!cursor.TryNextNumber(false, out var v))
            {
                Assert.True(cursor.TryNext(out var cell));
                Assert.True(TextCells.TryParseDouble(cell, false, out v));
            }
            Assert.Equal(double.Parse(texts[i], NumberStyles.Float, CultureInfo.InvariantCulture), v);
        }
        Assert.True(cursor.TryNextNumber(false, out var last));
        Assert.True(double.IsNaN(last)); // the trailing empty cell
        Assert.False(cursor.TryNext(out _));
    }

    [Property(MaxTest = 300)]
    public void WriteFixed6_MatchesF6WithinOneLastDigit_AndExactlyForSixDecimalValues(int seed)
    {
        var rng = new Random(seed);
        for (var i = 0; i < 50; i++)
        {
            var raw = (rng.NextDouble() - 0.5) * Math.Pow(10, rng.Next(-8, 12));
            var sixDecimals = Math.Round(raw, 6);
            if (Math.Abs(sixDecimals) >= 1e9)
            {
                sixDecimals = Math.Round(raw / 1e4, 6);
            }
            var written = Fixed6(raw);
            var diff = Math.Abs(double.Parse(written, CultureInfo.InvariantCulture) - double.Parse(raw.ToString("F6", CultureInfo.InvariantCulture), CultureInfo.InvariantCulture));
            // One unit of the last digit at most (a near-tie rounded the other way), plus the double spacing at this magnitude.
            Assert.True(diff <= 1e-6 + Math.Abs(raw) * 1e-15, $"{raw}: {written}");
            var exact = sixDecimals.ToString("F6", CultureInfo.InvariantCulture);
            Assert.Equal(exact == "-0.000000" ? "0.000000" : exact, Fixed6(sixDecimals));
        }
    }

    [Theory]
    [InlineData(0.0, "0.000000")]
    [InlineData(-0.0000004, "0.000000")]
    [InlineData(-0.0000005, "-0.000001")]
    [InlineData(2659.741943, "2659.741943")]
    [InlineData(-830.793884, "-830.793884")]
    [InlineData(123456789.5, "123456789.500000")]
    [InlineData(1e12, "1000000000000.000000")]
    public void WriteFixed6_KnownValues(double value, string expected)
    {
        Assert.Equal(expected, Fixed6(value));
    }

    private static string Fixed6(double value)
    {
        using var ms = new MemoryStream();
        var w = new Utf8TextWriter(ms);
        w.WriteFixed6(value);
        w.Flush();
        return Encoding.UTF8.GetString(ms.ToArray());
    }
}
