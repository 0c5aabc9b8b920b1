using MarkerRepair.NatNet.Transport;

namespace MarkerRepair.Cli.Live;

/// <summary>The NatNet log handler of the CLI: one line per message on standard error, with a UTC time.</summary>
internal static class StderrLog
{
    private static readonly Lock Gate = new();

    public static NatNetLogHandler Create(TextWriter error, NatNetLogLevel minimum = NatNetLogLevel.Information) => (level, message) =>
    {
        if (level < minimum)
        {
            return;
        }
        lock (Gate)
        {
            error.WriteLine($"{TimeProvider.System.GetUtcNow():HH:mm:ss.fff} {level.ToString().ToLowerInvariant()}: {message}");
        }
    };
}
