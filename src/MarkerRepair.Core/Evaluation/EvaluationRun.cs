using System.Globalization;
using MarkerRepair.Core.Evaluation.References;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Synthesis;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// One evaluation: places the trials of each scenario and gap length into corrupted copies of the
/// truth (trials never overlap in time, several per copy), calls every repair once per copy, and
/// scores the repairs and the references on the same copies. Not thread-safe; used once.
/// </summary>
internal sealed class EvaluationRun
{
    private const double RoundFill = 0.6;

    private readonly Take _truth;
    private readonly IReadOnlyList<NamedRepair> _repairs;
    private readonly EvaluationOptions _options;
    private readonly IProgress<double>? _progress;
    private readonly Xoshiro256 _rng;
    private readonly int _frames;
    private readonly int _markers;
    private readonly int _regionStart;
    private readonly int _margin;
    private readonly bool[] _mask;
    private readonly Vec3[] _track;
    private readonly Vec3[] _filled;
    private readonly List<string> _notes = [];
    private readonly List<EvaluationRow> _rows = [];
    private IReadOnlyList<MarkerGroup>? _groups;
    private long _cleanChecked;
    private int _repairCalls;
    private readonly bool[]?[] _changedInCleanTake;
    private readonly long[] _changedAlsoInCleanTake;
    private readonly long[] _changedSourceFilled;
    private readonly bool[] _sourceFilled;

    public EvaluationRun(Take truth, IReadOnlyList<NamedRepair> repairs, EvaluationOptions options, IProgress<double>? progress)
    {
        _truth = truth;
        _repairs = repairs;
        _options = options;
        _progress = progress;
        _rng = Xoshiro256.ForStream(options.Seed, 0xE7A1);
        _frames = truth.FrameCount;
        _markers = truth.MarkerCount;
        _margin = Math.Max(3, (int)Math.Ceiling(options.TrialSpacingSeconds * truth.FrameRateHz));
        _regionStart = Math.Max((int)Math.Ceiling(options.UntouchedSeconds * truth.FrameRateHz), 2);
        _mask = new bool[_frames * _markers];
        _track = new Vec3[_frames];
        _filled = new Vec3[_frames];
        _changedInCleanTake = new bool[]?[repairs.Count];
        _changedAlsoInCleanTake = new long[repairs.Count];
        _changedSourceFilled = new long[repairs.Count];
        _sourceFilled = SourceFilledSamples.Find(truth);
    }

    public EvaluationReport Run()
    {
        var jobs = new List<(Scenario Scenario, int Gap)>();
        foreach (var scenario in _options.Scenarios)
        {
            if (ScenarioNames.IsGap(scenario))
            {
                foreach (var gap in _options.GapsFrames)
                {
                    jobs.Add((scenario, gap));
                }
            }
            else
            {
                jobs.Add((scenario, 0));
            }
        }
        for (var j = 0; j < jobs.Count; j++)
        {
            RunJob(jobs[j].Scenario, jobs[j].Gap);
            _progress?.Report((j + 1.0) / jobs.Count);
        }
        var methods = new string[_repairs.Count];
        for (var i = 0; i < methods.Length; i++)
        {
            methods[i] = _repairs[i].Name;
        }
        var also = new Dictionary<string, long>(StringComparer.Ordinal);
        var sourceFilled = new Dictionary<string, long>(StringComparer.Ordinal);
        for (var i = 0; i < methods.Length; i++)
        {
            also[methods[i]] = _changedAlsoInCleanTake[i];
            sourceFilled[methods[i]] = _changedSourceFilled[i];
        }
        return new EvaluationReport(_truth.FrameRateHz, _frames, _truth.MarkerNames, _options, methods, _rows.AsReadOnly(),
            _cleanChecked, _repairCalls, _groups, _notes.AsReadOnly(), also, sourceFilled);
    }

    private IReadOnlyList<MarkerGroup> Groups()
    {
        if (_groups is not null)
        {
            return _groups;
        }
        if (_options.Segments is { } given)
        {
            var list = new List<MarkerGroup>(given.Count);
            for (var g = 0; g < given.Count; g++)
            {
                var sorted = given[g].ToArray();
                Array.Sort(sorted);
                list.Add(new MarkerGroup("segment" + (g + 1).ToString(CultureInfo.InvariantCulture), sorted));
            }
            _groups = list;
        }
        else
        {
            _groups = MarkerGrouping.Resolve(_truth);
        }
        return _groups;
    }

    private void RunJob(Scenario scenario, int gap)
    {
        var name = ScenarioNames.Name(scenario);
        var specs = BuildSpecs(scenario, gap);
        var rounds = Pack(specs, scenario, name, gap);
        var isGap = ScenarioNames.IsGap(scenario);
        var accumulators = new List<ErrorAccumulator>();
        foreach (var r in _repairs)
        {
            accumulators.Add(new ErrorAccumulator(r.Name, isRepair: true));
        }
        string[] references = isGap
            ? [ReferenceNames.HoldLast, ReferenceNames.ConstantVelocity, ReferenceNames.Linear, ReferenceNames.Pchip]
            : [ReferenceNames.AsCorrupted, ReferenceNames.HoldLast];
        foreach (var r in references)
        {
            accumulators.Add(new ErrorAccumulator(r, isRepair: false));
        }

        var trials = 0;
        foreach (var round in rounds)
        {
            trials += round.Count;
            Array.Clear(_mask);
            foreach (var t in round)
            {
                foreach (var m in t.Markers)
                {
                    for (var f = t.Start; f < t.End; f++)
                    {
                        _mask[f * _markers + m] = true;
                    }
                }
            }
            for (var r = 0; r < _repairs.Count; r++)
            {
                var corrupted = BuildCorrupted(round, scenario);
                var output = _repairs[r].Repair(corrupted);
                CheckOutput(output, _repairs[r].Name);
                ScoreRepair(output, round, accumulators[r], r);
            }
            _repairCalls++;
            if (isGap)
            {
                ScoreGapReferences(round, accumulators, _repairs.Count);
            }
            else
            {
                ScoreCorruptionReferences(round, scenario, accumulators, _repairs.Count);
            }
        }

        var seconds = isGap ? gap / _truth.FrameRateHz : 0;
        foreach (var a in accumulators)
        {
            _rows.Add(a.ToRow(scenario, gap, seconds, trials));
        }
    }

    private int TrialCount(Scenario scenario)
    {
        if (_options.TrialsPerGap > 0)
        {
            return _options.TrialsPerGap;
        }
        return scenario switch
        {
            Scenario.Single => Math.Max(40, _markers),
            Scenario.Segment => Math.Max(40, 2 * Groups().Count),
            Scenario.Multi => 40,
            Scenario.Spike => 60,
            Scenario.Swap => 40,
            _ => 40,
        };
    }

    private List<Trial> BuildSpecs(Scenario scenario, int gap)
    {
        var count = TrialCount(scenario);
        var specs = new List<Trial>(count);
        switch (scenario)
        {
            case Scenario.Single:
            {
                var order = new Cycle(_rng, _markers);
                for (var i = 0; i < count; i++)
                {
                    specs.Add(new Trial(0, gap, [order.Next()], Vec3.Zero));
                }
                break;
            }
            case Scenario.Segment:
            {
                var groups = new List<MarkerGroup>();
                foreach (var g in Groups())
                {
                    if (g.Markers.Count > 0)
                    {
                        groups.Add(g);
                    }
                }
                if (groups.Count == 0)
                {
                    _notes.Add("segment: no marker groups; skipped");
                    break;
                }
                var order = new Cycle(_rng, groups.Count);
                for (var i = 0; i < count; i++)
                {
                    specs.Add(new Trial(0, gap, [.. groups[order.Next()].Markers], Vec3.Zero));
                }
                break;
            }
            case Scenario.Multi:
            {
                var k = Math.Clamp((int)Math.Round(_options.MultiFraction * _markers, MidpointRounding.AwayFromZero), 1, _markers);
                var all = new int[_markers];
                for (var i = 0; i < count; i++)
                {
                    for (var m = 0; m < _markers; m++)
                    {
                        all[m] = m;
                    }
                    _rng.Shuffle(all);
                    var chosen = all[..k];
                    Array.Sort(chosen);
                    specs.Add(new Trial(0, gap, chosen, Vec3.Zero));
                }
                break;
            }
            case Scenario.Spike:
            {
                var order = new Cycle(_rng, _markers);
                for (var i = 0; i < count; i++)
                {
                    var length = _rng.NextInt(_options.MinSpikeFrames, _options.MaxSpikeFrames);
                    var offset = _rng.NextUnitVector() * (_rng.Uniform(_options.MinSpikeMm, _options.MaxSpikeMm) / 1000.0);
                    specs.Add(new Trial(0, length, [order.Next()], offset));
                }
                break;
            }
            case Scenario.Swap:
            {
                for (var i = 0; i < count; i++)
                {
                    specs.Add(new Trial(0, _rng.NextInt(_options.MinSwapFrames, _options.MaxSwapFrames), [], Vec3.Zero));
                }
                break;
            }
            default:
                throw new ArgumentOutOfRangeException(nameof(scenario), scenario, "unknown scenario");
        }
        return specs;
    }

    /// <summary>Places the trials into rounds (one corrupted take each) at random, non-overlapping
    /// positions after the untouched lead, each followed by the spacing margin.</summary>
    private List<List<Trial>> Pack(List<Trial> specs, Scenario scenario, string name, int gap)
    {
        var rounds = new List<List<Trial>>();
        var region = _frames - _regionStart;
        var tooLong = 0;
        var noPair = 0;
        var i = 0;
        while (i < specs.Count)
        {
            if (specs[i].Length + _margin > region)
            {
                tooLong++;
                i++;
                continue;
            }
            var used = 0;
            var j = i;
            while (j < specs.Count && specs[j].Length + _margin <= region
                && (j == i || used + specs[j].Length + _margin <= RoundFill * region))
            {
                used += specs[j].Length + _margin;
                j++;
            }
            var slack = region - used;
            var offsets = new int[j - i];
            for (var k = 0; k < offsets.Length; k++)
            {
                offsets[k] = _rng.NextInt(0, slack);
            }
            Array.Sort(offsets);
            var round = new List<Trial>(offsets.Length);
            var prefix = 0;
            for (var k = 0; k < offsets.Length; k++)
            {
                var spec = specs[i + k];
                var start = _regionStart + offsets[k] + prefix;
                prefix += spec.Length + _margin;
                var markers = spec.Markers;
                if (scenario == Scenario.Swap)
                {
                    markers = ChooseSwapPair(start, spec.Length);
                    if (markers.Length == 0)
                    {
                        noPair++;
                        continue;
                    }
                }
                round.Add(spec with { Start = start, Markers = markers });
            }
            if (round.Count > 0)
            {
                rounds.Add(round);
            }
            i = j;
        }
        if (tooLong > 0)
        {
            var what = ScenarioNames.IsGap(scenario) ? string.Create(CultureInfo.InvariantCulture, $"{name} {gap} frames") : name;
            _notes.Add(string.Create(CultureInfo.InvariantCulture,
                $"{what}: {tooLong} trial(s) do not fit in {_frames} frames after the untouched {_options.UntouchedSeconds:0.###} s and a {_margin}-frame spacing; skipped"));
        }
        if (noPair > 0)
        {
            _notes.Add(string.Create(CultureInfo.InvariantCulture,
                $"{name}: {noPair} trial(s) found no two markers closer than {_options.MaxSwapDistanceMetres * 1000:0} mm present throughout; skipped"));
        }
        return rounds;
    }

    private int[] ChooseSwapPair(int start, int length)
    {
        var candidates = new List<(int A, int B)>();
        var maxDistance = _options.MaxSwapDistanceMetres;
        for (var a = 0; a < _markers; a++)
        {
            var pa = _truth.Get(start, a);
            if (!pa.IsValid)
            {
                continue;
            }
            for (var b = a + 1; b < _markers; b++)
            {
                var pb = _truth.Get(start, b);
                if (pb.IsValid && Vec3.Distance(pa, pb) < maxDistance && PresentThroughout(a, start, length) && PresentThroughout(b, start, length))
                {
                    candidates.Add((a, b));
                }
            }
        }
        if (candidates.Count == 0)
        {
            return [];
        }
        var (x, y) = candidates[_rng.NextInt(candidates.Count)];
        return [x, y];
    }

    private bool PresentThroughout(int marker, int start, int length)
    {
        for (var f = start; f < start + length; f++)
        {
            if (!_truth.IsPresent(f, marker))
            {
                return false;
            }
        }
        return true;
    }

    private Take BuildCorrupted(List<Trial> round, Scenario scenario)
    {
        var take = new Take(_truth.FrameRateHz, _truth.FirstFrame, _truth.MarkerNames, _frames)
        {
            SourceUnit = _truth.SourceUnit,
            UpAxis = _truth.UpAxis,
            SourceFormat = _truth.SourceFormat,
        };
        Array.Copy(_truth.MarkerIds, take.MarkerIds, _markers);
        take.Metadata.AddRange(_truth.Metadata);
        Array.Copy(_truth.Positions, take.Positions, _truth.Positions.Length);
        var residuals = _truth.Residuals is null ? null : take.EnsureResiduals();
        if (residuals is not null)
        {
            Array.Copy(_truth.Residuals!, residuals, residuals.Length);
        }
        foreach (var t in round)
        {
            for (var f = t.Start; f < t.End; f++)
            {
                switch (scenario)
                {
                    case Scenario.Spike:
                    {
                        var m = t.Markers[0];
                        take.Set(f, m, _truth.Get(f, m) + t.OffsetMetres);
                        break;
                    }
                    case Scenario.Swap:
                        take.Set(f, t.Markers[0], _truth.Get(f, t.Markers[1]));
                        take.Set(f, t.Markers[1], _truth.Get(f, t.Markers[0]));
                        break;
                    default:
                        foreach (var m in t.Markers)
                        {
                            take.Set(f, m, Vec3.Missing);
                            if (residuals is not null)
                            {
                                residuals[f * _markers + m] = float.NaN;
                            }
                        }
                        break;
                }
            }
        }
        return take;
    }

    private void CheckOutput(Take? output, string method)
    {
        if (output is null)
        {
            throw new InvalidOperationException($"repair '{method}' returned null; it must return a take with the input's markers and frames");
        }
        if (output.FrameCount != _frames || output.MarkerCount != _markers)
        {
            throw new InvalidOperationException(string.Create(CultureInfo.InvariantCulture,
                $"repair '{method}' returned {output.FrameCount} frames x {output.MarkerCount} markers; expected {_frames} x {_markers} (the output must keep every marker and frame)"));
        }
        for (var m = 0; m < _markers; m++)
        {
            if (!string.Equals(output.MarkerNames[m], _truth.MarkerNames[m], StringComparison.Ordinal))
            {
                throw new InvalidOperationException(string.Create(CultureInfo.InvariantCulture,
                    $"repair '{method}' returned marker {m} as '{output.MarkerNames[m]}'; expected '{_truth.MarkerNames[m]}' (same markers, same order)"));
            }
        }
    }

    private void ScoreRepair(Take output, List<Trial> round, ErrorAccumulator accumulator, int repair)
    {
        foreach (var t in round)
        {
            foreach (var m in t.Markers)
            {
                for (var f = t.Start; f < t.End; f++)
                {
                    Score(accumulator, output.Get(f, m), _truth.Get(f, m));
                }
            }
        }
        var thresholdMetres = _options.ChangedThresholdMm / 1000.0;
        var inCleanTake = ChangedInCleanTake(repair);
        long changed = 0;
        long clean = 0;
        long also = 0;
        long sourceFilled = 0;
        var truth = _truth.Positions;
        var result = output.Positions;
        for (var i = 0; i < truth.Length; i++)
        {
            if (_mask[i] || !truth[i].IsValid)
            {
                continue;
            }
            clean++;
            if (Changed(result[i], truth[i], thresholdMetres))
            {
                changed++;
                if (inCleanTake[i])
                {
                    also++;
                }
                else if (_sourceFilled[i])
                {
                    sourceFilled++;
                }
            }
        }
        accumulator.AddChangedClean(changed);
        _changedAlsoInCleanTake[repair] += also;
        _changedSourceFilled[repair] += sourceFilled;
        if (repair == 0)
        {
            _cleanChecked += clean;
        }
    }

    /// <summary>Per sample: the repair changes it (by more than the threshold, or empties it) when given the
    /// uncorrupted take itself: the take's own glitches, which a correct repair rejects whatever is hidden.
    /// One extra repair per method, computed on first use.</summary>
    private bool[] ChangedInCleanTake(int repair)
    {
        if (_changedInCleanTake[repair] is { } known)
        {
            return known;
        }
        var output = _repairs[repair].Repair(_truth.Clone());
        CheckOutput(output, _repairs[repair].Name);
        var thresholdMetres = _options.ChangedThresholdMm / 1000.0;
        var truth = _truth.Positions;
        var result = output.Positions;
        var mask = new bool[truth.Length];
        for (var i = 0; i < truth.Length; i++)
        {
            mask[i] = truth[i].IsValid && Changed(result[i], truth[i], thresholdMetres);
        }
        _changedInCleanTake[repair] = mask;
        return mask;
    }

    /// <summary>A clean sample the repair changed: emptied, or moved by more than the threshold (metres).</summary>
    private static bool Changed(Vec3 result, Vec3 truth, double thresholdMetres) =>
        !result.IsValid || Vec3.Distance(result, truth) > thresholdMetres;

    private static void Score(ErrorAccumulator accumulator, Vec3 estimate, Vec3 truth)
    {
        if (!truth.IsValid)
        {
            return;
        }
        if (!estimate.IsValid)
        {
            accumulator.AddUnfilled();
        }
        else
        {
            accumulator.Add(Vec3.Distance(estimate, truth) * 1000.0);
        }
    }

    /// <summary>Loads one marker's truth track with the round's masked samples removed into <see cref="_track"/>.</summary>
    private void LoadMaskedTrack(int marker)
    {
        var positions = _truth.Positions;
        for (int f = 0, i = marker; f < _frames; f++, i += _markers)
        {
            _track[f] = _mask[i] ? Vec3.Missing : positions[i];
        }
    }

    private void ScoreGapReferences(List<Trial> round, List<ErrorAccumulator> accumulators, int first)
    {
        var markers = new SortedSet<int>();
        foreach (var t in round)
        {
            markers.UnionWith(t.Markers);
        }
        foreach (var m in markers)
        {
            LoadMaskedTrack(m);
            for (var r = 0; r < 4; r++)
            {
                var method = (ReferenceMethod)r;
                switch (method)
                {
                    case ReferenceMethod.HoldLast:
                        HoldLast.Fill(_track, _filled);
                        break;
                    case ReferenceMethod.ConstantVelocity:
                        ConstantVelocity.Fill(_track, _filled);
                        break;
                    case ReferenceMethod.Linear:
                        LinearInterpolation.Fill(_track, _filled);
                        break;
                    default:
                        Pchip.Fill(_track, _filled);
                        break;
                }
                var accumulator = accumulators[first + r];
                foreach (var t in round)
                {
                    if (Array.IndexOf(t.Markers, m) < 0)
                    {
                        continue;
                    }
                    for (var f = t.Start; f < t.End; f++)
                    {
                        Score(accumulator, _filled[f], _truth.Get(f, m));
                    }
                }
            }
        }
    }

    private void ScoreCorruptionReferences(List<Trial> round, Scenario scenario, List<ErrorAccumulator> accumulators, int first)
    {
        var asCorrupted = accumulators[first];
        var holdLast = accumulators[first + 1];
        foreach (var t in round)
        {
            for (var k = 0; k < t.Markers.Length; k++)
            {
                var m = t.Markers[k];
                for (var f = t.Start; f < t.End; f++)
                {
                    var corrupted = scenario == Scenario.Spike
                        ? _truth.Get(f, m) + t.OffsetMetres
                        : _truth.Get(f, t.Markers[1 - k]);
                    Score(asCorrupted, corrupted, _truth.Get(f, m));
                }
                LoadMaskedTrack(m);
                HoldLast.Fill(_track, _filled);
                for (var f = t.Start; f < t.End; f++)
                {
                    Score(holdLast, _filled[f], _truth.Get(f, m));
                }
            }
        }
    }
}
