using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// Applies realistic corruption to a copy of a clean take: single-marker and whole-segment occlusions
/// (log-uniform lengths), spikes, swaps of nearby markers and, optionally, markers that return
/// unlabeled. Events never overlap on a marker (a margin of 0.1 s is kept between them).
/// Not thread-safe; one instance per generation.
/// </summary>
internal sealed class Corruptor
{
    private const int PlacementAttempts = 40;

    private readonly Take _truth;
    private readonly SyntheticFigure _figure;
    private readonly SynthOptions _options;
    private readonly Xoshiro256 _rng;
    private readonly bool[] _busy;
    private readonly int _frames;
    private readonly int _markers;
    private readonly int _lead;
    private readonly int _margin;
    private readonly List<CorruptionEvent> _events = [];

    public Corruptor(Take truth, SyntheticFigure figure, SynthOptions options, Xoshiro256 rng)
    {
        _truth = truth;
        _figure = figure;
        _options = options;
        _rng = rng;
        _frames = truth.FrameCount;
        _markers = truth.MarkerCount;
        _busy = new bool[_frames * _markers];
        _lead = (int)Math.Ceiling(options.CleanLeadSeconds * truth.FrameRateHz);
        _margin = Math.Max(1, (int)Math.Ceiling(0.1 * truth.FrameRateHz));
    }

    public (Take Corrupted, IReadOnlyList<CorruptionEvent> Events) Run()
    {
        var minutes = _truth.DurationSeconds / 60.0;
        PlaceSegmentOcclusions(Count(_options.SegmentOcclusionsPerMinute, minutes));
        PlaceSwaps(Count(_options.SwapsPerMinute, minutes));
        PlaceOcclusions(Count(_options.OcclusionsPerMinute, minutes));
        PlaceSpikes(Count(_options.SpikesPerMinute, minutes));
        PlaceUnlabeledReturns(Count(_options.UnlabeledReturnsPerMinute, minutes));
        _events.Sort(static (a, b) => a.StartFrame != b.StartFrame ? a.StartFrame.CompareTo(b.StartFrame) : a.Kind.CompareTo(b.Kind));
        return (Apply(), _events.AsReadOnly());
    }

    private static int Count(double perMinute, double minutes) => (int)Math.Round(perMinute * minutes, MidpointRounding.AwayFromZero);

    private int OcclusionFrames()
    {
        var rate = _truth.FrameRateHz;
        var min = Math.Max(1, (int)Math.Ceiling(_options.MinOcclusionSeconds * rate - 1e-9));
        var max = Math.Max(min, (int)Math.Floor(_options.MaxOcclusionSeconds * rate + 1e-9));
        var seconds = Math.Exp(_rng.Uniform(Math.Log(_options.MinOcclusionSeconds), Math.Log(_options.MaxOcclusionSeconds)));
        return Math.Clamp((int)Math.Round(seconds * rate), min, max);
    }

    private bool TryStart(int length, out int start)
    {
        // Leave one clean frame at the end so every event has a measured sample after it.
        var last = _frames - length - 1;
        if (last < _lead)
        {
            start = -1;
            return false;
        }
        start = _rng.NextInt(_lead, last);
        return true;
    }

    private bool IsFree(int marker, int start, int length)
    {
        var from = Math.Max(0, start - _margin);
        var to = Math.Min(_frames, start + length + _margin);
        for (var f = from; f < to; f++)
        {
            if (_busy[f * _markers + marker])
            {
                return false;
            }
        }
        return true;
    }

    private void MarkBusy(int marker, int start, int length)
    {
        for (var f = start; f < start + length; f++)
        {
            _busy[f * _markers + marker] = true;
        }
    }

    private void PlaceSegmentOcclusions(int count)
    {
        for (var i = 0; i < count; i++)
        {
            var segment = _rng.NextInt(_figure.SegmentCount);
            var group = _figure.MarkerGroups[segment];
            var length = OcclusionFrames();
            for (var attempt = 0; attempt < PlacementAttempts; attempt++)
            {
                if (!TryStart(length, out var start))
                {
                    break;
                }
                var free = true;
                foreach (var m in group)
                {
                    free &= IsFree(m, start, length);
                }
                if (!free)
                {
                    continue;
                }
                foreach (var m in group)
                {
                    MarkBusy(m, start, length);
                }
                _events.Add(new CorruptionEvent(CorruptionKind.SegmentOcclusion, start, length, [.. group], segment, Vec3.Zero, -1, -1));
                break;
            }
        }
    }

    private void PlaceOcclusions(int count)
    {
        for (var i = 0; i < count; i++)
        {
            var length = OcclusionFrames();
            for (var attempt = 0; attempt < PlacementAttempts; attempt++)
            {
                var marker = _rng.NextInt(_markers);
                if (!TryStart(length, out var start))
                {
                    break;
                }
                if (!IsFree(marker, start, length))
                {
                    continue;
                }
                MarkBusy(marker, start, length);
                _events.Add(new CorruptionEvent(CorruptionKind.Occlusion, start, length, [marker], -1, Vec3.Zero, -1, -1));
                break;
            }
        }
    }

    private void PlaceSpikes(int count)
    {
        for (var i = 0; i < count; i++)
        {
            var length = _rng.NextInt(_options.MinSpikeFrames, _options.MaxSpikeFrames);
            var magnitude = _rng.Uniform(_options.MinSpikeMm, _options.MaxSpikeMm) / 1000.0;
            var displacement = _rng.NextUnitVector() * magnitude;
            for (var attempt = 0; attempt < PlacementAttempts; attempt++)
            {
                var marker = _rng.NextInt(_markers);
                if (!TryStart(length, out var start))
                {
                    break;
                }
                if (!IsFree(marker, start, length))
                {
                    continue;
                }
                MarkBusy(marker, start, length);
                _events.Add(new CorruptionEvent(CorruptionKind.Spike, start, length, [marker], -1, displacement, -1, -1));
                break;
            }
        }
    }

    private void PlaceSwaps(int count)
    {
        var rate = _truth.FrameRateHz;
        var min = Math.Max(1, (int)Math.Round(_options.MinSwapSeconds * rate));
        var max = Math.Max(min, (int)Math.Round(_options.MaxSwapSeconds * rate));
        var candidates = new List<(int A, int B)>();
        for (var i = 0; i < count; i++)
        {
            var length = _rng.NextInt(min, max);
            for (var attempt = 0; attempt < PlacementAttempts; attempt++)
            {
                if (!TryStart(length, out var start))
                {
                    break;
                }
                candidates.Clear();
                for (var a = 0; a < _markers; a++)
                {
                    var pa = _truth.Get(start, a);
                    for (var b = a + 1; b < _markers; b++)
                    {
                        if (Vec3.Distance(pa, _truth.Get(start, b)) < _options.MaxSwapDistanceMetres
                            && IsFree(a, start, length) && IsFree(b, start, length))
                        {
                            candidates.Add((a, b));
                        }
                    }
                }
                if (candidates.Count == 0)
                {
                    continue;
                }
                var (ma, mb) = candidates[_rng.NextInt(candidates.Count)];
                MarkBusy(ma, start, length);
                MarkBusy(mb, start, length);
                _events.Add(new CorruptionEvent(CorruptionKind.Swap, start, length, [ma, mb], -1, Vec3.Zero, -1, -1));
                break;
            }
        }
    }

    private void PlaceUnlabeledReturns(int count)
    {
        var column = _markers;
        var minLength = Math.Max(3, (int)Math.Ceiling(0.3 * _truth.FrameRateHz));
        for (var i = 0; i < count; i++)
        {
            var length = Math.Max(minLength, OcclusionFrames());
            for (var attempt = 0; attempt < PlacementAttempts; attempt++)
            {
                var marker = _rng.NextInt(_markers);
                if (!TryStart(length, out var start))
                {
                    break;
                }
                if (!IsFree(marker, start, length))
                {
                    continue;
                }
                MarkBusy(marker, start, length);
                var gap = Math.Max(1, length / 3);
                _events.Add(new CorruptionEvent(CorruptionKind.UnlabeledReturn, start, length, [marker], -1, Vec3.Zero, column, start + gap));
                column++;
                break;
            }
        }
    }

    private Take Apply()
    {
        var extra = 0;
        foreach (var e in _events)
        {
            if (e.Kind == CorruptionKind.UnlabeledReturn)
            {
                extra++;
            }
        }
        var names = new List<string>(_truth.MarkerNames);
        for (var k = 0; k < extra; k++)
        {
            names.Add("Unlabeled " + (1000 + k).ToString(CultureInfo.InvariantCulture));
        }
        var corrupted = new Take(_truth.FrameRateHz, _truth.FirstFrame, names, _frames)
        {
            SourceUnit = _truth.SourceUnit,
            UpAxis = _truth.UpAxis,
        };
        for (var f = 0; f < _frames; f++)
        {
            _truth.Frame(f).CopyTo(corrupted.Frame(f));
        }
        foreach (var e in _events)
        {
            for (var f = e.StartFrame; f < e.EndFrame; f++)
            {
                switch (e.Kind)
                {
                    case CorruptionKind.Occlusion:
                    case CorruptionKind.SegmentOcclusion:
                        foreach (var m in e.Markers)
                        {
                            corrupted.Set(f, m, Vec3.Missing);
                        }
                        break;
                    case CorruptionKind.Spike:
                        corrupted.Set(f, e.Markers[0], _truth.Get(f, e.Markers[0]) + e.DisplacementMetres);
                        break;
                    case CorruptionKind.Swap:
                        corrupted.Set(f, e.Markers[0], _truth.Get(f, e.Markers[1]));
                        corrupted.Set(f, e.Markers[1], _truth.Get(f, e.Markers[0]));
                        break;
                    case CorruptionKind.UnlabeledReturn:
                        corrupted.Set(f, e.Markers[0], Vec3.Missing);
                        if (f >= e.ReturnFrame)
                        {
                            corrupted.Set(f, e.UnlabeledColumn, _truth.Get(f, e.Markers[0]));
                        }
                        break;
                    default:
                        throw new InvalidOperationException("unknown corruption kind " + e.Kind);
                }
            }
        }
        return corrupted;
    }
}
