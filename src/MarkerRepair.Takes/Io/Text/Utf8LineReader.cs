namespace MarkerRepair.Takes.Io.Text;

/// <summary>
/// Reads a UTF-8 text stream record by record into a reused byte buffer: no allocation per line.
/// Accepts LF, CRLF and lone CR line ends, skips a UTF-8 byte order mark, and (when asked) keeps a
/// quoted cell that contains a line break inside one record. Line numbers are 1-based physical lines.
/// </summary>
internal sealed class Utf8LineReader
{
    private readonly Stream _stream;
    private readonly bool _quotedRecords;
    private readonly long _streamStart;
    private byte[] _buffer;
    private int _start;
    private int _end;
    private bool _eof;
    private bool _bomChecked;
    private long _consumedBeforeBuffer;
    private int _nextLine = 1;

    /// <summary>Creates the reader; it does not own <paramref name="stream"/>.</summary>
    /// <param name="stream">The text.</param>
    /// <param name="quotedRecords">True for CSV: a line break inside double quotes does not end the record.</param>
    /// <param name="bufferSize">Initial buffer size in bytes; grows for longer lines.</param>
    public Utf8LineReader(Stream stream, bool quotedRecords, int bufferSize = 1 << 16)
    {
        _stream = stream;
        _quotedRecords = quotedRecords;
        _buffer = new byte[Math.Max(bufferSize, 16)];
        _streamStart = stream.CanSeek ? stream.Position : 0;
    }

    /// <summary>The physical line number (1-based) where the record last returned starts.</summary>
    public int LineNumber { get; private set; }

    /// <summary>The physical line number the next record would start on.</summary>
    public int NextLineNumber => _nextLine;

    /// <summary>Bytes of the stream consumed so far (records returned plus their line ends).</summary>
    public long BytesConsumed => _consumedBeforeBuffer + _start;

    /// <summary>Bytes left in a seekable stream after the records returned so far, or -1 when unknown.</summary>
    public long BytesRemaining => _stream.CanSeek ? Math.Max(0, _stream.Length - _streamStart - BytesConsumed) : -1;

    /// <summary>Reads the next record without its line end. Returns false at the end of the stream.</summary>
    public bool TryReadLine(out ReadOnlySpan<byte> line)
    {
        if (!_bomChecked)
        {
            SkipByteOrderMark();
        }
        var searched = 0;
        var quoteParity = 0;
        var physicalLines = 1;
        while (true)
        {
            var available = _buffer.AsSpan(_start + searched, _end - _start - searched);
            var nl = available.IndexOfAny((byte)'\n', (byte)'\r');
            if (nl >= 0)
            {
                if (available[nl] == (byte)'\r' && nl + 1 == available.Length && !_eof && Fill())
                {
                    continue; // need the next byte to know whether this is CRLF
                }
                if (_quotedRecords)
                {
                    quoteParity ^= available[..nl].Count((byte)'"') & 1;
                }
                var terminator = available[nl] == (byte)'\r' && nl + 1 < available.Length && available[nl + 1] == (byte)'\n' ? 2 : 1;
                if (quoteParity == 0)
                {
                    line = _buffer.AsSpan(_start, searched + nl);
                    LineNumber = _nextLine;
                    _nextLine += physicalLines;
                    _start += searched + nl + terminator;
                    return true;
                }
                searched += nl + terminator;
                physicalLines++;
                continue;
            }
            if (_quotedRecords)
            {
                quoteParity ^= available.Count((byte)'"') & 1;
            }
            searched += available.Length;
            if (!Fill())
            {
                if (_end > _start)
                {
                    line = _buffer.AsSpan(_start, _end - _start);
                    LineNumber = _nextLine;
                    _nextLine += physicalLines;
                    _start = _end;
                    return true;
                }
                line = default;
                return false;
            }
        }
    }

    /// <summary>Reads more bytes after <see cref="_end"/>, compacting or growing the buffer. False at end of stream.</summary>
    private bool Fill()
    {
        if (_eof)
        {
            return false;
        }
        if (_start > 0)
        {
            var live = _end - _start;
            Buffer.BlockCopy(_buffer, _start, _buffer, 0, live);
            _consumedBeforeBuffer += _start;
            _start = 0;
            _end = live;
        }
        if (_end == _buffer.Length)
        {
            Array.Resize(ref _buffer, checked(_buffer.Length * 2));
        }
        var read = _stream.Read(_buffer, _end, _buffer.Length - _end);
        if (read <= 0)
        {
            _eof = true;
            return false;
        }
        _end += read;
        return true;
    }

    /// <summary>On the first read: fills at least three bytes (or to the end) and skips a UTF-8 BOM.</summary>
    private void SkipByteOrderMark()
    {
        _bomChecked = true;
        while (_end - _start < 3 && Fill())
        {
        }
        if (_end - _start >= 3 && _buffer[_start] == 0xEF && _buffer[_start + 1] == 0xBB && _buffer[_start + 2] == 0xBF)
        {
            _start += 3;
        }
    }
}
