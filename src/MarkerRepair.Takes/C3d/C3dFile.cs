using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Reads and writes C3D motion-capture files (www.c3d.org). Reading accepts the Intel, DEC and
/// MIPS processor types and float or integer point storage; positions come back in metres, in the
/// file's own axes (<see cref="Take.UpAxis"/> is set from POINT:Y_SCREEN when it says +Z or +Y).
/// Missing samples (negative residual, NaN, or all-zero coordinates) are <c>Vec3.Missing</c>;
/// residuals are in metres. Every parameter, the analog data and the header events are kept in
/// <see cref="Take.SourceDocument"/> so that writing the take again preserves them. Writing produces
/// Intel C3D. Stateless and thread-safe; a take must not be modified while it is written.
/// </summary>
public static class C3dFile
{
    /// <summary>Reads a C3D file.</summary>
    /// <param name="path">The file; errors name it.</param>
    /// <exception cref="TakeFormatException">The file is not a valid C3D file (message names the byte offset or parameter).</exception>
    public static Take Read(string path)
    {
        ArgumentNullException.ThrowIfNull(path);
        using var stream = new FileStream(path, FileMode.Open, FileAccess.Read, FileShare.Read, 1 << 16);
        return Read(stream, path);
    }

    /// <summary>Reads a C3D file from <paramref name="stream"/> (from its current position to its end).</summary>
    /// <param name="stream">The content; not closed.</param>
    /// <param name="nameForErrors">The name errors use, normally the path.</param>
    /// <exception cref="TakeFormatException">The content is not a valid C3D file.</exception>
    public static Take Read(Stream stream, string nameForErrors)
    {
        ArgumentNullException.ThrowIfNull(stream);
        ArgumentNullException.ThrowIfNull(nameForErrors);
        return C3dReader.Read(ReadAll(stream, nameForErrors), nameForErrors);
    }

    /// <summary>
    /// Writes <paramref name="take"/> as an Intel C3D file. Points are floats unless
    /// <see cref="C3dWriteOptions.IntegerStorage"/>; the unit is <see cref="C3dWriteOptions.Units"/> or the
    /// take's <see cref="Take.SourceUnit"/>. When the take was read from C3D, every original parameter,
    /// the analog data and the events are written again, with the point parameters (LABELS, USED,
    /// FRAMES, SCALE, UNITS, RATE, DATA_START...) replaced to match the take. Missing samples get
    /// residual -1 and zero coordinates; samples a repair estimated (provenance other than Measured or
    /// Relabelled) get residual 0 and camera mask 0; measured samples keep their residual and camera mask.
    /// </summary>
    /// <param name="take">The take (positions in metres).</param>
    /// <param name="stream">Destination; written from its current position, not closed.</param>
    /// <param name="options">Encoding options; null for the defaults.</param>
    /// <exception cref="TakeFormatException">The take cannot be represented in C3D (too many markers, parameters too large).</exception>
    public static void Write(Take take, Stream stream, C3dWriteOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(take);
        ArgumentNullException.ThrowIfNull(stream);
        C3dWriter.Write(take, stream, options ?? new C3dWriteOptions());
    }

    private static byte[] ReadAll(Stream stream, string name)
    {
        if (stream.CanSeek)
        {
            var remaining = stream.Length - stream.Position;
            if (remaining > Array.MaxLength)
            {
                throw new TakeFormatException(name, string.Empty, FormattableString.Invariant(
                    $"the file is {remaining} bytes long, larger than a C3D file this reader accepts"));
            }
            var bytes = new byte[Math.Max(0, remaining)];
            var read = 0;
            while (read < bytes.Length)
            {
                var n = stream.Read(bytes, read, bytes.Length - read);
                if (n == 0)
                {
                    return bytes.AsSpan(0, read).ToArray();
                }
                read += n;
            }
            return bytes;
        }
        using var copy = new MemoryStream();
        stream.CopyTo(copy);
        return copy.ToArray();
    }
}
