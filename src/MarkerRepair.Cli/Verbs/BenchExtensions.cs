using System.CommandLine;
using MarkerRepair.Cli.Infrastructure;

namespace MarkerRepair.Cli.Verbs;

/// <summary>Further bench subcommands (the NatNet relay latency bench).</summary>
internal static class BenchExtensions
{
    public static IEnumerable<Command> Create(CliConsole console)
    {
        _ = console;
        yield break;
    }
}
