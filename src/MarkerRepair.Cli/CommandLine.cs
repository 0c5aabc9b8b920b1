using System.CommandLine;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Cli.Verbs;

namespace MarkerRepair.Cli;

/// <summary>The <c>markerrepair</c> command line: verbs, help and exit codes (0 ok, 1 runtime failure, 2 bad input or usage).</summary>
internal static class CommandLine
{
    public static int Run(string[] args) => Run(args, CliConsole.System());

    public static int Run(string[] args, CliConsole console)
    {
        var root = Build(console);
        var parse = root.Parse(args);
        if (parse.Errors.Count > 0)
        {
            foreach (var error in parse.Errors)
            {
                console.Error.WriteLine("error: " + error.Message);
            }
            console.Error.WriteLine("Run 'markerrepair --help' or 'markerrepair VERB --help' for usage.");
            return ExitCodes.BadInput;
        }
        var config = new InvocationConfiguration { Output = console.Out, Error = console.Error };
        return parse.Invoke(config);
    }

    public static RootCommand Build(CliConsole console)
    {
        var root = new RootCommand(
            "MarkerRepair: repairs optical motion capture (gaps, jumps, swaps) live over NatNet and in replay of Motive CSV, C3D and TRC takes.");
        foreach (var verb in Verbs(console))
        {
            root.Subcommands.Add(verb);
        }
        return root;
    }

    private static IEnumerable<Command> Verbs(CliConsole console)
    {
        yield return InfoVerb.Create(console);
        yield return ConvertVerb.Create(console);
        yield return SynthVerb.Create(console);
        yield return RepairVerb.Create(console);
        yield return EvaluateVerb.Create(console);
        yield return CalibrateVerb.Create(console);
        yield return ServeVerb.Create(console);
        yield return LiveVerb.Create(console);
        yield return BenchVerb.Create(console);
        yield return DemoVerb.Create(console);
    }
}
