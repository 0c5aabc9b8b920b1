namespace MarkerRepair.Takes.Io;

/// <summary>
/// Writes a file through a temporary file in the same folder and renames it into place, so that
/// a failed write leaves no partial output, and refuses to overwrite the input it was read from.
/// </summary>
public static class AtomicFile
{
    /// <summary>Writes <paramref name="path"/> by calling <paramref name="write"/> on a temporary file,
    /// then renaming it over <paramref name="path"/>. On any exception the temporary file is deleted
    /// and <paramref name="path"/> is untouched.</summary>
    /// <param name="path">Destination.</param>
    /// <param name="write">Writes the content.</param>
    /// <param name="inputPaths">Files that must not be overwritten (the inputs of the job).</param>
    public static void Write(string path, Action<Stream> write, params string[] inputPaths)
    {
        ArgumentNullException.ThrowIfNull(path);
        ArgumentNullException.ThrowIfNull(write);
        var full = Path.GetFullPath(path);
        foreach (var input in inputPaths ?? [])
        {
            if (!string.IsNullOrEmpty(input) && string.Equals(Path.GetFullPath(input), full, StringComparison.Ordinal))
            {
                throw new TakeFormatException(path, string.Empty, "refusing to overwrite the input file; choose another output path");
            }
        }
        var dir = Path.GetDirectoryName(full);
        if (!string.IsNullOrEmpty(dir))
        {
            Directory.CreateDirectory(dir);
        }
        var temp = Path.Combine(dir ?? ".", "." + Path.GetFileName(full) + "." + Guid.NewGuid().ToString("N")[..8] + ".tmp");
        try
        {
            using (var stream = new FileStream(temp, FileMode.CreateNew, FileAccess.Write, FileShare.None, 1 << 16))
            {
                write(stream);
                stream.Flush(flushToDisk: false);
            }
            File.Move(temp, full, overwrite: true);
        }
        catch
        {
            try
            {
                File.Delete(temp);
            }
            catch (IOException)
            {
                // The original error matters more than a leftover temporary file.
            }
            throw;
        }
    }
}
