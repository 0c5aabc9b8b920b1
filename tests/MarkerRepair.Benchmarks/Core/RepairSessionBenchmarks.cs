using BenchmarkDotNet.Attributes;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.Benchmarks.Core;

/// <summary>
/// The per-frame cost of a <see cref="RepairSession"/> (prediction, jump and swap detection, filter
/// update, provenance) on a 41-marker frame at 120 Hz. <c>Clean</c>: every marker measured;
/// <c>Corrupted</c>: about 10 % of the markers hidden and a spike every few frames, so the gap, jump and
/// reacquire paths run too. The motion is periodic (10 s), so the session runs in steady state for ever.
/// Run: <c>dotnet run -c Release --project tests/MarkerRepair.Benchmarks -- --filter '*RepairSession*' --job short</c>.
/// </summary>
[MemoryDiagnoser]
public class RepairSessionBenchmarks
{
    private const int Markers = 41;
    private const int Period = 1200;
    private const double Rate = 120;

    private Vec3[] _positions = [];
    private bool[] _hidden = [];
    private RepairSession _session = null!;
    private MarkerFrame _frame = null!;
    private long _frameNumber;

    [Params(false, true)]
    public bool Corrupted { get; set; }

    [GlobalSetup]
    public void Setup()
    {
        var rng = new Random(1);
        _positions = new Vec3[Period * Markers];
        _hidden = new bool[Period * Markers];
        var names = new string[Markers];
        for (var m = 0; m < Markers; m++)
        {
            names[m] = "M" + m.ToString(System.Globalization.CultureInfo.InvariantCulture);
            var offset = new Vec3(rng.NextDouble() - 0.5, 0.2 + 1.4 * rng.NextDouble(), rng.NextDouble() - 0.5);
            var amplitude = 0.02 + 0.25 * rng.NextDouble();
            var hz = 0.1 * (4 + rng.Next(12));
            var dir = new Vec3(rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble() - 0.5).Normalized();
            for (var f = 0; f < Period; f++)
            {
                var t = f / Rate;
                var noise = new Vec3(rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble() - 0.5) * 0.001;
                var p = offset + dir * (amplitude * Math.Sin(2 * Math.PI * hz * t)) + noise;
                if (Corrupted && rng.NextDouble() < 0.01)
                {
                    p += new Vec3(0, 0.08, 0); // a one-frame spike
                }
                _positions[f * Markers + m] = p;
            }
            if (Corrupted && m % 10 == 0)
            {
                for (var f = 100 + 20 * m; f < 220 + 20 * m; f++)
                {
                    _hidden[f * Markers + m] = true;
                }
            }
        }
        _session = new RepairSession(names, Rate, RepairOptions.Default);
        _frame = _session.CreateFrame(0);
        for (var i = 0; i < 2 * Period; i++)
        {
            ProcessFrame();
        }
    }

    [Benchmark]
    public void ProcessFrame()
    {
        var f = (int)(_frameNumber % Period);
        _frame.FrameNumber = _frameNumber++;
        var baseIndex = f * Markers;
        for (var m = 0; m < Markers; m++)
        {
            if (_hidden[baseIndex + m])
            {
                _frame.SetMissing(m);
            }
            else
            {
                _frame.SetMeasured(m, _positions[baseIndex + m]);
            }
        }
        _session.Process(_frame);
    }
}
