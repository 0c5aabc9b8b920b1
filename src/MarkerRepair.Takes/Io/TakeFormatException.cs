namespace MarkerRepair.Takes.Io;

/// <summary>
/// A take file that cannot be read or written as asked: names the file and where in it
/// (line, byte offset, parameter or field). The command line maps it to exit code 2.
/// </summary>
public sealed class TakeFormatException : Exception
{
    /// <summary>Creates the error.</summary>
    /// <param name="path">The file concerned.</param>
    /// <param name="location">Where in the file, e.g. "line 7", "byte 512", "parameter POINT:SCALE"; may be empty.</param>
    /// <param name="reason">What is wrong, in plain words.</param>
    public TakeFormatException(string path, string location, string reason)
        : base(Format(path, location, reason))
    {
        FilePath = path;
        Location = location;
        Reason = reason;
    }

    /// <summary>Creates the error with an inner exception.</summary>
    public TakeFormatException(string path, string location, string reason, Exception inner)
        : base(Format(path, location, reason), inner)
    {
        FilePath = path;
        Location = location;
        Reason = reason;
    }

    public TakeFormatException()
        : this(string.Empty, string.Empty, "invalid take file")
    {
    }

    public TakeFormatException(string message)
        : this(string.Empty, string.Empty, message)
    {
    }

    public TakeFormatException(string message, Exception innerException)
        : this(string.Empty, string.Empty, message, innerException)
    {
    }

    /// <summary>The file concerned.</summary>
    public string FilePath { get; }

    /// <summary>Where in the file ("line 7", "byte 512", "parameter POINT:SCALE"), or empty.</summary>
    public string Location { get; }

    /// <summary>What is wrong.</summary>
    public string Reason { get; }

    private static string Format(string path, string location, string reason)
    {
        if (string.IsNullOrEmpty(path))
        {
            return reason;
        }
        return string.IsNullOrEmpty(location) ? $"{path}: {reason}" : $"{path}: {location}: {reason}";
    }
}
