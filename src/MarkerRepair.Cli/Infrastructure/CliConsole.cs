namespace MarkerRepair.Cli.Infrastructure;

/// <summary>Where a verb writes: standard output for results, standard error for logs and errors.
/// Tests pass their own writers. Progress bars only appear on an interactive terminal.</summary>
internal sealed class CliConsole
{
    public CliConsole(TextWriter output, TextWriter error, bool interactive)
    {
        Out = output;
        Error = error;
        Interactive = interactive;
    }

    public TextWriter Out { get; }

    public TextWriter Error { get; }

    /// <summary>True when standard error is a terminal (progress bars, status lines).</summary>
    public bool Interactive { get; }

    public static CliConsole System() => new(
        global::System.Console.Out,
        global::System.Console.Error,
        !global::System.Console.IsErrorRedirected && !global::System.Console.IsOutputRedirected
            && !string.Equals(Environment.GetEnvironmentVariable("CI"), "true", StringComparison.OrdinalIgnoreCase));
}
