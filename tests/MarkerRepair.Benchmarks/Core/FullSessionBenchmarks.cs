using BenchmarkDotNet.Attributes;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Benchmarks.Core;

/// <summary>
/// The per-frame cost of the whole realtime session with a body model: filter and detection, relabelling,
/// the rigid fits of the synthetic figure's 13 segments, the skeleton, the donor fill and its guard, and the fusion, on its 41-marker
/// frame at 120 Hz. The take (60 s, corrupted with the synthesiser's occlusions, segment occlusions, spikes
/// and swaps) is replayed in a loop, frame numbers always increasing, so the session stays in steady state.
/// Run: <c>dotnet run -c Release --project tests/MarkerRepair.Benchmarks -- --filter '*FullSession*' --job short</c>.
/// </summary>
[MemoryDiagnoser]
public class FullSessionBenchmarks
{
    private Take _take = null!;
    private RepairSession _session = null!;
    private MarkerFrame _frame = null!;
    private long _frameNumber;

    [Params(false, true)]
    public bool Corrupted { get; set; }

    [GlobalSetup]
    public void Setup()
    {
        var clean = SyntheticCapture.Generate(new SynthOptions { Seconds = 60, Corrupt = false, IncludePoses = false }).Truth;
        _take = Corrupted ? SyntheticCapture.Generate(new SynthOptions { Seconds = 60, IncludePoses = false }).Corrupted : clean;
        var model = BodyModel.Calibrate(clean);
        // The stages a realtime session with this model runs (RepairStages.ForLayout): relabel, rigid bodies,
        // skeleton, and the donor fill with its guard.
        _session = new RepairSession(_take.MarkerNames, _take.FrameRateHz, RepairOptions.Default, RepairStages.ForLayout(_take.MarkerNames, _take.FrameRateHz, model));
        _frame = _session.CreateFrame(0);
        for (var i = 0; i < 2 * _take.FrameCount; i++)
        {
            ProcessFrame();
        }
    }

    [Benchmark]
    public void ProcessFrame()
    {
        var n = _take.MarkerCount;
        var f = (int)(_frameNumber % _take.FrameCount);
        _frame.FrameNumber = _frameNumber++;
        var positions = _take.Positions;
        var baseIndex = f * n;
        for (var m = 0; m < n; m++)
        {
            var p = positions[baseIndex + m];
            if (p.IsValid)
            {
                _frame.SetMeasured(m, p);
            }
            else
            {
                _frame.SetMissing(m);
            }
        }
        _session.Process(_frame);
    }
}
