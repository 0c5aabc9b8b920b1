using System.CommandLine;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.NatNet.Bench;

namespace MarkerRepair.Cli.Verbs;

/// <summary><c>bench relay</c>: the NatNet relay latency bench on loopback.</summary>
internal static class BenchExtensions
{
    public static IEnumerable<Command> Create(CliConsole console)
    {
        var rate = new Option<double?>("--rate") { Description = "Frame rate, Hz (default 240; 1000 with --stress)." };
        var markers = new Option<int?>("--markers") { Description = "Labeled markers per frame (default 50; 300 with --stress, in actors of 50)." };
        var seconds = new Option<double>("--seconds") { Description = "Measured duration (s).", DefaultValueFactory = _ => 60 };
        var stress = new Option<bool>("--stress") { Description = "1000 Hz with 300 markers (several actors): counts dropped frames." };
        var command = new Command(
            "relay",
            "Relay latency on 127.0.0.1: (1) inside the process, from the upstream datagram's arrival to the repaired datagram's send; " +
            "(2) end to end, sender to receiver through the relay, beside a bare forwarder (receive, send unchanged) in the same run; " +
            "p50, p99 and max, and frames dropped.")
        {
            rate, markers, seconds, stress,
        };
        command.SetAction(parse => VerbRunner.Run(console, () =>
        {
            var s = parse.GetValue(seconds);
            if (!(s > 0) || s > 24 * 3600)
            {
                throw new UsageException("--seconds must be above 0");
            }
            var isStress = parse.GetValue(stress);
            var hz = parse.GetValue(rate) ?? (isStress ? RelayBenchOptions.StressRateHz : 240);
            var o = new RelayBenchOptions
            {
                Stress = isStress,
                Seconds = s,
                RateHz = hz,
                Markers = parse.GetValue(markers) ?? (isStress ? RelayBenchOptions.StressMarkers : 50),
                // The stages live uses: without a model, the body model is learned online.
                StageFactory = names => RepairStages.ForLayout(names, hz, null),
            };
            var result = RelayLatencyBench.Run(o, console.Error);
            console.Out.WriteLine(result.ToText());
            return result.RelayFramesDropped == 0 ? ExitCodes.Ok : ExitCodes.Failure;
        }));
        yield return command;
    }
}
