namespace MarkerRepair.Core.Model;

/// <summary>A body model file or definition that cannot be used: names the source and the field.</summary>
public sealed class BodyModelException : FormatException
{
    /// <summary>Creates the exception.</summary>
    /// <param name="sourceName">File name or other name of the source.</param>
    /// <param name="field">JSON path of the offending field, e.g. <c>segments[2].markers[0].position</c>.</param>
    /// <param name="reason">What is wrong.</param>
    /// <param name="inner">The underlying exception, if any.</param>
    public BodyModelException(string sourceName, string field, string reason, Exception? inner = null)
        : base($"{sourceName}: {field}: {reason}", inner)
    {
        SourceName = sourceName;
        Field = field;
        Reason = reason;
    }

    /// <summary>Creates an exception with a message only.</summary>
    public BodyModelException()
        : this("body model", "$", "invalid")
    {
    }

    /// <summary>Creates an exception with a message only.</summary>
    public BodyModelException(string message)
        : this("body model", "$", message)
    {
    }

    /// <summary>Creates an exception with a message and inner exception.</summary>
    public BodyModelException(string message, Exception innerException)
        : this("body model", "$", message, innerException)
    {
    }

    /// <summary>File name or other name of the source.</summary>
    public string SourceName { get; }

    /// <summary>JSON path of the offending field.</summary>
    public string Field { get; }

    /// <summary>What is wrong.</summary>
    public string Reason { get; }
}
