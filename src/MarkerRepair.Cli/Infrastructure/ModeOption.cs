using System.CommandLine;
using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>The <c>--mode realtime|offline</c> option.</summary>
internal static class ModeOption
{
    public static Option<string> Create()
    {
        var option = new Option<string>("--mode")
        {
            Description = "realtime (default): strictly causal, frame t uses frames up to t only, as live. offline: uses the whole take.",
            DefaultValueFactory = _ => "realtime",
            HelpName = "realtime|offline",
        };
        option.AcceptOnlyFromAmong("realtime", "offline");
        return option;
    }

    public static RepairMode Parse(string? text) => text switch
    {
        null or "realtime" => RepairMode.Realtime,
        "offline" => RepairMode.Offline,
        _ => throw new UsageException($"--mode: '{text}' is not realtime or offline"),
    };
}
