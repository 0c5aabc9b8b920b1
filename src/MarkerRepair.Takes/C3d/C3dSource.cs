using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// The bytes of a C3D file being read, with the bounds check that precedes every read and the
/// errors that name the file and the byte offset or parameter.
/// </summary>
internal sealed class C3dSource
{
    private readonly byte[] _bytes;

    public C3dSource(byte[] bytes, string name)
    {
        _bytes = bytes;
        Name = name;
    }

    /// <summary>The name errors use (normally the path).</summary>
    public string Name { get; }

    /// <summary>Length of the file in bytes.</summary>
    public long Length => _bytes.Length;

    /// <summary>True when <paramref name="count"/> bytes from <paramref name="offset"/> are inside the file.</summary>
    public bool Has(long offset, long count) => offset >= 0 && count >= 0 && offset <= _bytes.Length - count;

    /// <summary>The bytes at <paramref name="offset"/>; throws a truncation error naming <paramref name="what"/> when they are not all there.</summary>
    public ReadOnlySpan<byte> Slice(long offset, long count, string what)
    {
        if (!Has(offset, count))
        {
            throw At(offset, FormattableString.Invariant(
                $"file truncated: {what} needs {count} bytes from here but the file has only {_bytes.Length} bytes"));
        }
        return _bytes.AsSpan((int)offset, (int)count);
    }

    /// <summary>An error located at a byte offset.</summary>
    public TakeFormatException At(long offset, string reason) =>
        new(Name, FormattableString.Invariant($"byte {offset}"), reason);

    /// <summary>An error located at a parameter.</summary>
    public TakeFormatException AtParameter(string group, string parameter, string reason) =>
        new(Name, $"parameter {group}:{parameter}", reason);
}
