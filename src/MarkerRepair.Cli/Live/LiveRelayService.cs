using System.Globalization;
using MarkerRepair.Cli.Infrastructure;
using MarkerRepair.NatNet.Transport.Relay;
using Microsoft.Extensions.Hosting;

namespace MarkerRepair.Cli.Live;

/// <summary>Runs the relay as a hosted service: starts it, refreshes the status line, disposes it (flushing the recording) on stop.</summary>
internal sealed class LiveRelayService : BackgroundService
{
    private readonly NatNetRelay _relay;
    private readonly LiveRepairStatus _status;
    private readonly CliConsole _console;
    private readonly LiveSettings _settings;

    public LiveRelayService(NatNetRelay relay, LiveRepairStatus status, CliConsole console, LiveSettings settings)
    {
        _relay = relay;
        _status = status;
        _console = console;
        _settings = settings;
    }

    protected override async Task ExecuteAsync(CancellationToken stoppingToken)
    {
        var interval = _console.Interactive ? TimeSpan.FromMilliseconds(500) : TimeSpan.FromSeconds(Math.Max(1, _settings.StatusIntervalSeconds));
        using var timer = new PeriodicTimer(interval);
        try
        {
            while (await timer.WaitForNextTickAsync(stoppingToken).ConfigureAwait(false))
            {
                var line = Status();
                if (_console.Interactive)
                {
                    _console.Error.Write("\r" + line.PadRight(Math.Min(200, Math.Max(0, Console.BufferWidth - 1))));
                }
                else
                {
                    _console.Error.WriteLine(line);
                }
            }
        }
        catch (OperationCanceledException)
        {
        }
        if (_console.Interactive)
        {
            _console.Error.WriteLine();
        }
        _console.Error.WriteLine("stopping: " + Status());
        _relay.Dispose();
        _console.Error.WriteLine(_settings.Record is null ? "stopped" : $"stopped; recording flushed to {_settings.Record}");
    }

    private string Status()
    {
        var s = _relay.Statistics;
        var lat = _relay.Latency.Summarize();
        return string.Create(CultureInfo.InvariantCulture,
            $"upstream {_relay.Upstream.State} | frames in {s.FramesIn} out {s.FramesOut} dropped {s.FramesDropped} | repaired markers {_status.LastFrameRepaired} now, {_status.TotalRepaired} total | added latency p50 {lat.P50Microseconds:0} us p99 {lat.P99Microseconds:0} us | clients {_relay.Downstream.ClientCount}");
    }
}
