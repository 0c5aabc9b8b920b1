using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Donor fills (<see cref="FrameStagePoint.RigidBody"/>), needing no body model: a marker that stops being
/// measured (a gap, or a rejected measurement) is carried by the markers whose distance to it has recently been
/// the most constant, wherever they are in the body model, if there is one. At the last frame the marker was
/// trusted, every marker's position is kept; in each frame of the gap the <see cref="DonorFillOptions.Donors"/>
/// best-ranked donors that are measured now are fitted by Horn from those kept positions to their current ones
/// (weighted by the constancy of their distance), and the marker's kept position is moved by the same transform.
/// This is the gap-edge rigid fill of the post-processing tools (Vicon's and Motive's "rigid body" fill from
/// donor markers), made causal and automatic, and it works for the markers a segmentation leaves alone (skin
/// markers on the trunk or at a joint) and for groups that are rigid only for a while.
/// <para>The standard deviation it offers is calibrated online, not assumed: shadow fills of measured markers
/// (<see cref="DonorFillOptions.ShadowRateHz"/> started per second, the markers taking turns) are
/// checked against the measurement 1, 2, 4, ... 256 frames later; per gap age, the mean square error per axis and the
/// mean of the donors' distance variance plus the measurement variance are kept, pooled over the markers and per
/// marker (blended with the pool until the marker has samples of its own), and their ratio (a ratio of means: a mean
/// of per-shadow ratios is ruled by the shadows with the steadiest donors, and on the tennis serve gave gap fills two
/// to ten times their error as uncertainty) times its own donors' spread is a fill's standard deviation. The fusion then takes this fill where it beats the filter's
/// extrapolation and the segment fits, and leaves it where it does not. Provenance
/// <see cref="SampleProvenance.RigidBody"/>. Positions metres. Preallocated; allocation-free per frame; not
/// thread-safe (one session's thread).</para>
/// </summary>
public sealed class DonorFillStage : IFrameStage, ISwapGeometry
{
    /// <summary>Gap-age buckets of the calibration: ages 1, 2, 4, ..., 256 frames.</summary>
    internal const int Buckets = 9;

    private const int RingFrames = 4;
    private const int ShadowRing = 512;
    private const int PriorSamples = 4;

    /// <summary>The calibration before any shadow has been measured: RMS error per axis over the donors' distance
    /// spread, at ages 1, 2, 4, ... 256 frames (measured on the tennis serve and the synthetic walk; conservative).</summary>
    private static readonly double[] DefaultRatios = [0.6, 0.8, 1.2, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0];

    private readonly int _n;
    private readonly int _k;
    private readonly DonorFillOptions _options;
    private readonly PairDistanceStats _pairs;
    private readonly PairDistanceStats _labelPairs;
    private readonly PairChirality _chirality;
    private readonly bool[] _clean;
    private readonly bool[] _unswapped;
    private readonly bool[] _trusted;
    private readonly Vec3[] _ring;
    private readonly long[] _lastTrustedTick;
    private readonly long[] _lastTrustedFrame;
    private readonly bool[] _inGap;
    private readonly bool[] _refValid;
    private readonly Vec3[] _ref;
    private readonly long[] _refFrame;
    private readonly int[] _order;
    private readonly double[] _orderSd;
    private readonly int[] _orderCount;
    private readonly Quat[] _lastRotation;
    private readonly Vec3[] _template;
    private readonly Vec3[] _current;
    private readonly double[] _weights;
    private readonly int[] _pick;
    private readonly int[] _shadowMarker;
    private readonly long[] _shadowTick;
    private readonly Vec3[] _shadowPositions;
    private readonly int[] _shadowDonors;
    private readonly int[] _shadowDonorCount;
    private readonly double[] _shadowSigma2;
    private readonly double[] _ratioMs;
    private readonly double[] _gapRatio;
    private readonly double[] _markerE2;
    private readonly double[] _markerS2;
    private readonly double[] _poolE2;
    private readonly double[] _poolS2;
    private readonly int[] _ratioCount;
    private readonly double[] _ratio;
    private readonly double[] _markerMs;
    private readonly int[] _markerCount;
    private readonly double[] _inverse;
    private readonly int _shadowEvery;
    private long _tick;
    private int _shadowCursor;

    /// <summary>Creates the stage for a marker layout.</summary>
    /// <param name="markerCount">Markers in the session's layout.</param>
    /// <param name="frameRateHz">The nominal frame rate, Hz.</param>
    /// <param name="options">Tunables, or null for the defaults.</param>
    public DonorFillStage(int markerCount, double frameRateHz, DonorFillOptions? options = null)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(markerCount);
        if (!(frameRateHz > 0) || !double.IsFinite(frameRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), frameRateHz, "frame rate must be positive and finite");
        }
        _options = options ?? DonorFillOptions.Default;
        _options.Validate();
        _n = markerCount;
        _k = _options.Donors;
        _shadowEvery = (int)Math.Clamp(Math.Round(frameRateHz / _options.ShadowRateHz), 2, int.MaxValue / 2);
        _pairs = new PairDistanceStats(markerCount, frameRateHz, _options.WindowSeconds, _options.PairSampleRateHz);
        _labelPairs = new PairDistanceStats(markerCount, frameRateHz, LabelWindowSeconds, LabelPairSampleRateHz);
        _chirality = new PairChirality(markerCount, _pairs, frameRateHz);
        _clean = new bool[_n];
        _unswapped = new bool[_n];
        _trusted = new bool[_n];
        _ring = new Vec3[RingFrames * _n];
        _lastTrustedTick = new long[_n];
        _lastTrustedFrame = new long[_n];
        _inGap = new bool[_n];
        _refValid = new bool[_n];
        _ref = new Vec3[_n * _n];
        _refFrame = new long[_n];
        _order = new int[_n * _n];
        _orderSd = new double[_n * _n];
        _orderCount = new int[_n];
        _lastRotation = new Quat[_n];
        _gapRatio = new double[_n];
        _template = new Vec3[_k];
        _current = new Vec3[_k];
        _weights = new double[_k];
        _pick = new int[_k];
        _shadowMarker = new int[ShadowRing];
        _shadowTick = new long[ShadowRing];
        _shadowPositions = new Vec3[ShadowRing * (_k + 1)];
        _shadowDonors = new int[ShadowRing * _k];
        _shadowDonorCount = new int[ShadowRing];
        _shadowSigma2 = new double[ShadowRing];
        _ratioMs = new double[Buckets];
        _ratioCount = new int[Buckets];
        _ratio = new double[Buckets];
        _markerMs = new double[_n * Buckets];
        _markerE2 = new double[_n * Buckets];
        _markerS2 = new double[_n * Buckets];
        _poolE2 = new double[Buckets];
        _poolS2 = new double[Buckets];
        _markerCount = new int[_n * Buckets];
        _inverse = Filtering.InverseCounts.Table(Math.Max(_options.CalibrationMemorySamples, Math.Max(PriorSamples, MarkerMemorySamples)));
        Reset();
    }

    /// <inheritdoc />
    public FrameStagePoint Point => FrameStagePoint.RigidBody;

    /// <summary>The options.</summary>
    public DonorFillOptions Options => _options;

    /// <summary>The calibrated ratio (RMS fill error per axis over the donors' spread) at gap age
    /// <paramref name="ageFrames"/> frames: interpolated in log2 of the age between the buckets, never decreasing with age.</summary>
    public double ErrorRatio(long ageFrames)
    {
        var x = Math.Log2(Math.Max(1, ageFrames));
        if (x >= Buckets - 1)
        {
            return _ratio[Buckets - 1];
        }
        var b = (int)x;
        var t = x - b;
        return _ratio[b] + (t * (_ratio[b + 1] - _ratio[b]));
    }

    /// <summary>The pair-distance statistics that rank the donors.</summary>
    internal PairDistanceStats Pairs => _pairs;

    /// <summary>Per marker: trusted (accepted and measured) in the current frame.</summary>
    internal ReadOnlySpan<bool> Trusted => _trusted;

    /// <summary>The donors of a marker in a gap, best first (empty when it is not in a gap or has none).</summary>
    internal ReadOnlySpan<int> Ranking(int marker) =>
        _inGap[marker] ? _order.AsSpan(marker * _n, _orderCount[marker]) : [];

    /// <summary>
    /// The ratio for marker <paramref name="marker"/> at gap age <paramref name="ageFrames"/>: per bucket its own shadows'
    /// mean square error over their mean spread, blended with the pooled one (worth <see cref="MarkerPriorSamples"/> of its own samples), never
    /// decreasing with age, interpolated in log2 of the age. A marker whose fills err more than the body's do (a shin
    /// marker whose best donors are across the knee) gets its own, larger, uncertainty.
    /// </summary>
    public double ErrorRatio(int marker, long ageFrames)
    {
        var x = Math.Min(Math.Log2(Math.Max(1, ageFrames)), Buckets - 1);
        var b = (int)x;
        var running = 0.0;
        var below = 0.0;
        for (var q = 0; q <= Math.Min(b + 1, Buckets - 1); q++)
        {
            var c = _markerCount[(marker * Buckets) + q];
            var ms = ((c * _markerMs[(marker * Buckets) + q]) + (MarkerPriorSamples * _ratioMs[q])) / (c + MarkerPriorSamples);
            running = Math.Max(running, Math.Sqrt(ms));
            if (q == b)
            {
                below = running;
            }
        }
        return b >= Buckets - 1 ? below : below + ((x - b) * (running - below));
    }

    /// <summary>Pooled samples a marker's own calibration is blended with.</summary>
    internal const int MarkerPriorSamples = 8;

    /// <summary>Samples a marker's own calibration remembers per bucket.</summary>
    internal const int MarkerMemorySamples = 16;

    /// <summary>Shadow samples measured so far in each gap-age bucket (the prior's pseudo-samples excluded).</summary>
    internal int CalibrationSamples(int bucket) => Math.Max(0, _ratioCount[bucket] - PriorSamples);

    /// <inheritdoc />
    public void Process(MarkerFrame frame, RepairContext context)
    {
        ArgumentNullException.ThrowIfNull(frame);
        ArgumentNullException.ThrowIfNull(context);
        var status = context.Status;
        var raw = context.Measurements;
        var n = _n;
        var row = (int)(_tick % RingFrames) * n;
        for (var i = 0; i < n; i++)
        {
            var trusted = RigidBodyStage.IsAccepted(status[i]) && raw[i].IsValid;
            _trusted[i] = trusted;
            _clean[i] = trusted && status[i] == MeasurementStatus.Accepted;
            _unswapped[i] = trusted && status[i] != MeasurementStatus.Swapped;
            _ring[row + i] = trusted ? raw[i] : Vec3.Missing;
        }
        var measurementVariance = context.MeasurementSdMetres * context.MeasurementSdMetres;
        for (var i = 0; i < n; i++)
        {
            if (_trusted[i])
            {
                _lastTrustedTick[i] = _tick;
                _lastTrustedFrame[i] = context.FrameNumber;
                _inGap[i] = false;
                _refValid[i] = false;
                continue;
            }
            if (!_inGap[i])
            {
                _inGap[i] = true;
                StartGap(i);
            }
            if (_refValid[i])
            {
                Fill(i, raw, context, measurementVariance);
            }
        }
        if (_tick % _shadowEvery == 0)
        {
            StartShadow(raw, measurementVariance);
        }
        EvaluateShadows(raw, measurementVariance);
        // Not from measurements a running swap exchanged: the statistics would learn the session's labelling within a
        // second, and a wrong exchange could no longer be vetoed (on the tennis serve one lasted 231 frames).
        _pairs.Update(raw, _unswapped);
        _labelPairs.Update(raw, _unswapped);
        var previous = (int)((_tick + RingFrames - 1) % RingFrames) * n;
        _chirality.Update(raw, _clean, _tick > 0 ? _ring.AsSpan(previous, n) : default);
        _tick++;
    }

    /// <inheritdoc />
    public void Reset()
    {
        _pairs.Reset();
        _labelPairs.Reset();
        _chirality.Reset();
        Array.Clear(_trusted);
        Array.Fill(_ring, Vec3.Missing);
        Array.Fill(_lastTrustedTick, -1L);
        Array.Clear(_lastTrustedFrame);
        Array.Clear(_inGap);
        Array.Clear(_refValid);
        Array.Clear(_orderCount);
        Array.Fill(_lastRotation, Quat.Identity);
        Array.Clear(_gapRatio);
        Array.Fill(_shadowTick, -1L);
        Array.Clear(_markerMs);
        Array.Clear(_markerE2);
        Array.Clear(_markerS2);
        Array.Clear(_poolE2);
        Array.Clear(_poolS2);
        Array.Clear(_markerCount);
        for (var b = 0; b < Buckets; b++)
        {
            _ratioMs[b] = DefaultRatios[b] * DefaultRatios[b];
            _ratioCount[b] = PriorSamples;
        }
        UpdateRatios();
        _tick = 0;
        _shadowCursor = 0;
    }

    /// <summary>The marker's first untrusted frame: keep every marker's position at its last trusted frame (still in
    /// the ring) and rank its donors by the constancy of their distance to it.</summary>
    private void StartGap(int i)
    {
        _refValid[i] = false;
        _gapRatio[i] = 0;
        _orderCount[i] = 0;
        var last = _lastTrustedTick[i];
        if (last < 0 || _tick - last >= RingFrames)
        {
            return;
        }
        var n = _n;
        var row = (int)(last % RingFrames) * n;
        var baseIndex = i * n;
        Array.Copy(_ring, row, _ref, baseIndex, n);
        _refFrame[i] = _lastTrustedFrame[i];
        var count = 0;
        for (var j = 0; j < n; j++)
        {
            if (j == i || !_ref[baseIndex + j].IsValid)
            {
                continue;
            }
            var sd = _pairs.Sd(i, j);
            if (!double.IsNaN(sd))
            {
                count = InsertRanked(_order.AsSpan(baseIndex, n), _orderSd.AsSpan(baseIndex, n), count, j, sd);
            }
        }
        _orderCount[i] = count;
        _lastRotation[i] = Quat.Identity;
        _refValid[i] = count >= 3 && _ref[baseIndex + i].IsValid;
    }

    /// <inheritdoc />
    int ISwapGeometry.Judge(int i, int j, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status, ReadOnlySpan<bool> doubtful)
    {
        var verdict = JudgeBy(_pairs, SwapJudgeMinError, i, j, raw, status, doubtful);
        if (verdict >= 0 && JudgeBy(_labelPairs, LabelJudgeMinError, i, j, raw, status, doubtful) < 0)
        {
            // The distances of the last 20 s back the source's labels. The recent ones learn whatever labelling the
            // measurements had over 2 s: a swap missed (or ended too early) for that long made them back the exchanged
            // labels, and the real markers' return was then taken for a swap, kept to the end of the take (on the
            // tennis serve seeds 6, 9 and 11 of the swap scenario, 556, 1395 and 574 clean measurements changed).
            verdict = -1;
        }
        // The distances cannot tell a mirror-symmetric pair's labellings apart (the two wrist markers either side of the
        // forearm); the side each marker sits on can.
        return verdict != 0 ? verdict : _chirality.Judge(i, j, raw, status, doubtful);
    }

    /// <summary>Which labelling of markers <paramref name="i"/> and <paramref name="j"/> the distances of
    /// <paramref name="stats"/> back: -1 the source's (their measurements as they came), 1 the exchanged, 0 neither;
    /// <paramref name="minError"/> is the least mean squared normalised distance error per partner a losing labelling
    /// must show.</summary>
    private int JudgeBy(PairDistanceStats stats, double minError, int i, int j, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status,
        ReadOnlySpan<bool> doubtful)
    {
        var own = 0.0;
        var exchanged = 0.0;
        var partners = 0;
        Score(stats, i, raw[i], raw[j], j, raw, status, doubtful, ref own, ref exchanged, ref partners);
        Score(stats, j, raw[j], raw[i], i, raw, status, doubtful, ref own, ref exchanged, ref partners);
        if (partners < SwapJudgePartners)
        {
            return 0;
        }
        if (SwapJudgeSourceRatio * own <= exchanged && exchanged >= minError * partners)
        {
            return -1;
        }
        return SwapJudgeRatio * exchanged <= own && own >= minError * partners ? 1 : 0;
    }

    /// <inheritdoc />
    int ISwapGeometry.Prefer(int i, Vec3 measured, Vec3 predicted, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status, ReadOnlySpan<bool> doubtful)
    {
        var own = 0.0;
        var other = 0.0;
        var partners = 0;
        Score(_pairs, i, measured, predicted, i, raw, status, doubtful, ref own, ref other, ref partners);
        if (partners < PreferPartners)
        {
            return 0;
        }
        if (SwapJudgeRatio * own <= other && other >= SwapJudgeMinError * partners && own <= SwapJudgeMinError * partners)
        {
            return 1;
        }
        return SwapJudgeRatio * other <= own && own >= SwapJudgeMinError * partners ? -1 : 0;
    }

    /// <inheritdoc />
    double ISwapGeometry.MeanDistance(int i, int j) => _pairs.Mean(i, j);

    /// <inheritdoc />
    bool ISwapGeometry.Place(int i, Vec3 measured, Vec3 alternative, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status,
        ReadOnlySpan<bool> doubtful, double measurementVariance, out double measuredD2, out double alternativeD2)
    {
        measuredD2 = double.NaN;
        alternativeD2 = double.NaN;
        var last = _lastTrustedTick[i];
        if (last < 0 || !measured.IsValid || !alternative.IsValid)
        {
            return false;
        }
        var n = _n;
        // The positions at its last trusted frame: still in the ring, or (in a gap, as a run of rejections is to this
        // stage) the gap's own copy of them.
        ReadOnlySpan<Vec3> then;
        if (_inGap[i])
        {
            if (!_refValid[i])
            {
                return false;
            }
            then = _ref.AsSpan(i * n, n);
        }
        else if (_tick - last < RingFrames)
        {
            then = _ring.AsSpan((int)(last % RingFrames) * n, n);
        }
        else
        {
            return false;
        }
        Span<int> pick = stackalloc int[_k];
        Span<double> pickSd = stackalloc double[_k];
        var count = 0;
        for (var j = 0; j < n; j++)
        {
            if (j == i || status[j] == MeasurementStatus.Missing || !raw[j].IsValid || doubtful[j] || !then[j].IsValid)
            {
                continue;
            }
            var sd = _pairs.Sd(i, j);
            if (!double.IsNaN(sd))
            {
                count = InsertRanked(pick, pickSd, count, j, sd);
            }
        }
        if (count < 3)
        {
            return false;
        }
        Span<Vec3> template = stackalloc Vec3[count];
        Span<Vec3> current = stackalloc Vec3[count];
        Span<double> weights = stackalloc double[count];
        for (var q = 0; q < count; q++)
        {
            var j = pick[q];
            template[q] = then[j];
            current[q] = raw[j];
            weights[q] = 1.0 / ((pickSd[q] * pickSd[q]) + measurementVariance);
        }
        if (!HornSolver.TrySolve(template, current, weights, out var fit))
        {
            return false;
        }
        var placed = fit.Pose.Apply(then[i]);
        // As the gap's own fill would be: never less certain than the gap has been.
        var ratio = ErrorRatio(i, Math.Max(1, _tick - last));
        if (_inGap[i])
        {
            ratio = Math.Max(ratio, _gapRatio[i]);
        }
        // The fill's variance, and the measurement's own.
        var variance = measurementVariance + FillVariance(i, pick[..count], ratio, measurementVariance);
        measuredD2 = (measured - placed).LengthSquared / variance;
        alternativeD2 = (alternative - placed).LengthSquared / variance;
        return true;
    }

    /// <summary>Fewest partners for a verdict between a marker's measurement and its prediction: a single marker has
    /// no second marker's partners to add.</summary>
    internal const int PreferPartners = 3;

    /// <summary>Adds, over marker <paramref name="i"/>'s best-ranked partners measured in this frame (the lowest
    /// spread of their distance to it), the squared normalised distance errors (capped) of the source's position
    /// <paramref name="source"/> and of the exchanged one.</summary>
    private void Score(PairDistanceStats stats, int i, Vec3 source, Vec3 exchange, int other, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status,
        ReadOnlySpan<bool> doubtful, ref double own, ref double exchanged, ref int partners)
    {
        if (!source.IsValid || !exchange.IsValid)
        {
            return;
        }
        Span<int> best = stackalloc int[SwapJudgeRanked];
        Span<double> bestSd = stackalloc double[SwapJudgeRanked];
        var count = 0;
        for (var p = 0; p < _n; p++)
        {
            if (p == i || p == other || status[p] == MeasurementStatus.Missing || !raw[p].IsValid || doubtful[p])
            {
                continue;
            }
            var sd = stats.Sd(i, p);
            if (sd <= SwapJudgeMaxSdMetres)
            {
                count = InsertRanked(best, bestSd, count, p, sd);
            }
        }
        for (var k = 0; k < count; k++)
        {
            var p = best[k];
            var mean = stats.Mean(i, p);
            var scale = bestSd[k] + SwapJudgeSdFloorMetres;
            var zo = ((source - raw[p]).Length - mean) / scale;
            var ze = ((exchange - raw[p]).Length - mean) / scale;
            own += Math.Min(zo * zo, SwapJudgeCap);
            exchanged += Math.Min(ze * ze, SwapJudgeCap);
            partners++;
        }
    }

    /// <summary>The memory of the distances that keep the labels (a second opinion for the swap judge), seconds: ten
    /// times the donors' default window (<see cref="DonorFillOptions.WindowSeconds"/>), so that a missed swap of a few
    /// seconds cannot rewrite it.</summary>
    internal const double LabelWindowSeconds = 20;

    /// <summary>How often each pair is sampled for those distances, Hz.</summary>
    internal const double LabelPairSampleRateHz = 10;

    /// <summary>The least mean squared normalised distance error per partner for a labelling to lose by those distances:
    /// half of <see cref="SwapJudgeMinError"/>, as 20 s of motion spread every pair's distance more than 2 s do (with 4,
    /// the tennis serve's swap scenario at seed 9 kept 1387 changed measurements instead of 320).</summary>
    internal const double LabelJudgeMinError = 2;

    /// <summary>Partners per marker the swap judge scores: the lowest spread of their distance to it.</summary>
    internal const int SwapJudgeRanked = 4;

    /// <summary>Partners whose distance to the marker has spread more than this are no evidence, metres.</summary>
    internal const double SwapJudgeMaxSdMetres = 0.05;

    /// <summary>Added to a pair's spread when a distance error is normalised, metres (skin markers and noise).</summary>
    internal const double SwapJudgeSdFloorMetres = 0.003;

    /// <summary>Most a single partner adds (a squared normalised error of five spreads): one glitched partner cannot decide.</summary>
    internal const double SwapJudgeCap = 25;

    /// <summary>Fewest partners (of the two markers together) for a verdict.</summary>
    internal const int SwapJudgePartners = 2;

    /// <summary>An exchange wins when the source's labels' summed error is at least this many times the exchange's.</summary>
    internal const double SwapJudgeRatio = 3;

    /// <summary>For the source's labels the ratio is only this: they need no proof, and the statistics soon learn
    /// from an exchange that should not have started (on the tennis serve they backed one within 20 frames).</summary>
    internal const double SwapJudgeSourceRatio = 2;

    /// <summary>... and at least this per partner (two spreads squared): two labellings that both fit are a tie.</summary>
    internal const double SwapJudgeMinError = 4;

    /// <summary>Inserts marker <paramref name="j"/> with spread <paramref name="sd"/> into the ranking of
    /// <paramref name="count"/> entries in <paramref name="order"/> and <paramref name="orderSd"/> (ascending spread),
    /// keeping at most their length (one no better than the last of a full ranking is dropped). Returns the new count.</summary>
    private static int InsertRanked(Span<int> order, Span<double> orderSd, int count, int j, double sd)
    {
        var capacity = order.Length;
        if (count == capacity && sd >= orderSd[count - 1])
        {
            return count;
        }
        var at = count < capacity ? count++ : count - 1;
        while (at > 0 && orderSd[at - 1] > sd)
        {
            orderSd[at] = orderSd[at - 1];
            order[at] = order[at - 1];
            at--;
        }
        orderSd[at] = sd;
        order[at] = j;
        return count;
    }

    /// <summary>A fill's variance per axis, metres squared: the measurement's, plus the calibrated ratio squared times the
    /// donors' spread (with their measurement variance).</summary>
    private double FillVariance(int i, ReadOnlySpan<int> donors, double ratio, double measurementVariance) =>
        measurementVariance + (ratio * ratio * (DonorVariance(i, donors) + measurementVariance));

    /// <summary>The donors' spread: the harmonic mean of the variances of their distances to marker <paramref name="i"/>,
    /// metres squared. The fit weighs each donor by the inverse of that variance plus the measurement's, so it leans on
    /// the steadiest; the plain mean, which the least steady donor dominated, said a fill was as uncertain as its worst
    /// donor. (The shadows that calibrate the ratio fit their donors unweighted, but state this same spread.) Measured
    /// with `evaluate --mode realtime` (geometric mean of RMSE over every gap cell, against the plain mean): synthetic
    /// take 0.930 over seeds 1 to 7, tennis serve 0.977/0.975/1.007 (seeds 1 to 3), wheelchair sprint 0.872 (single
    /// gaps of 0.5 s 46.7 to 20.9 mm), Eb015pr 1.018, offline 0.970; the shadows calibrate its ratio as before.</summary>
    private double DonorVariance(int i, ReadOnlySpan<int> donors)
    {
        var inverse = 0.0;
        foreach (var j in donors)
        {
            var sd = _pairs.Sd(i, j);
            inverse += 1.0 / Math.Max(sd * sd, MinDonorVariance);
        }
        return donors.Length / inverse;
    }

    /// <summary>Floor of a donor's distance variance in <see cref="DonorVariance"/>, metres squared (1 um squared).</summary>
    private const double MinDonorVariance = 1e-12;

    private void Fill(int i, ReadOnlySpan<Vec3> raw, RepairContext context, double measurementVariance)
    {
        var baseIndex = i * _n;
        var count = _orderCount[i];
        var k = 0;
        for (var q = 0; q < count && k < _k; q++)
        {
            var j = _order[baseIndex + q];
            if (!_trusted[j])
            {
                continue;
            }
            var sd = _orderSd[baseIndex + q];
            _template[k] = _ref[baseIndex + j];
            _current[k] = raw[j];
            _weights[k] = 1.0 / ((sd * sd) + measurementVariance);
            _pick[k] = j;
            k++;
        }
        if (k < 3)
        {
            return;
        }
        if (!HornSolver.TrySolve(_template.AsSpan(0, k), _current.AsSpan(0, k), _weights.AsSpan(0, k), HornOptions.WithPrior(_lastRotation[i]), out var fit))
        {
            return;
        }
        _lastRotation[i] = fit.Pose.Rotation;
        var estimate = fit.Pose.Apply(_ref[baseIndex + i]);
        var age = Math.Max(1, context.FrameNumber - _refFrame[i]);
        // The calibration goes on learning during the gap, but the gap's own uncertainty only grows with its age.
        var ratio = _gapRatio[i] = Math.Max(_gapRatio[i], ErrorRatio(i, age));
        var sdOut = Math.Sqrt(FillVariance(i, _pick.AsSpan(0, k), ratio, measurementVariance));
        context.OfferEstimate(i, estimate, sdOut, SampleProvenance.RigidBody);
    }

    /// <summary>Starts a shadow fill of the next measured marker (in turn) that has three measured donors.</summary>
    private void StartShadow(ReadOnlySpan<Vec3> raw, double measurementVariance)
    {
        var slot = (int)(_tick % ShadowRing);
        _shadowTick[slot] = -1;
        var n = _n;
        // A marker has n - 1 possible donors, and its row of the ranking n slots: a layout of fewer than four markers
        // has no shadow (nor a fill) to make (with two or three a row of Donors slots ran past the table's end).
        var capacity = Math.Min(_k, n - 1);
        if (capacity < 3)
        {
            return;
        }
        for (var tries = 0; tries < n; tries++)
        {
            var c = _shadowCursor;
            _shadowCursor = c + 1 == n ? 0 : c + 1;
            if (!_trusted[c])
            {
                continue;
            }
            // Its best donors measured now, as a real gap's would be, ranked in marker c's own row of the ranking
            // (in use only while c is in a gap, and c is measured now).
            var picked = 0;
            var at0 = c * n;
            for (var j = 0; j < n; j++)
            {
                if (j == c || !_trusted[j])
                {
                    continue;
                }
                var sd = _pairs.Sd(c, j);
                if (!double.IsNaN(sd))
                {
                    picked = InsertRanked(_order.AsSpan(at0, capacity), _orderSd.AsSpan(at0, capacity), picked, j, sd);
                }
            }
            if (picked < 3)
            {
                continue;
            }
            var p = slot * (_k + 1);
            _shadowPositions[p] = raw[c];
            for (var q = 0; q < picked; q++)
            {
                var j = _order[(c * n) + q];
                _shadowDonors[(slot * _k) + q] = j;
                _shadowPositions[p + 1 + q] = raw[j];
            }
            _shadowMarker[slot] = c;
            _shadowDonorCount[slot] = picked;
            _shadowSigma2[slot] = DonorVariance(c, _shadowDonors.AsSpan(slot * _k, picked)) + measurementVariance;
            _shadowTick[slot] = _tick;
            return;
        }
    }

    /// <summary>Checks the shadows that are 1, 2, 4, ... 256 frames old against this frame's measurements.</summary>
    private void EvaluateShadows(ReadOnlySpan<Vec3> raw, double measurementVariance)
    {
        var changed = false;
        for (var b = 0; b < Buckets; b++)
        {
            var started = _tick - (1L << b);
            if (started < 0)
            {
                break;
            }
            var slot = (int)(started % ShadowRing);
            if (_shadowTick[slot] != started)
            {
                continue;
            }
            var c = _shadowMarker[slot];
            if (!_trusted[c])
            {
                continue;
            }
            var p = slot * (_k + 1);
            var k = 0;
            for (var q = 0; q < _shadowDonorCount[slot]; q++)
            {
                var j = _shadowDonors[(slot * _k) + q];
                if (!_trusted[j])
                {
                    continue;
                }
                _template[k] = _shadowPositions[p + 1 + q];
                _current[k] = raw[j];
                _weights[k] = 1.0;
                k++;
            }
            if (k < 3 || !HornSolver.TrySolve(_template.AsSpan(0, k), _current.AsSpan(0, k), _weights.AsSpan(0, k), HornOptions.WithPrior(Quat.Identity), out var fit))
            {
                continue;
            }
            var error2 = (fit.Pose.Apply(_shadowPositions[p]) - raw[c]).LengthSquared;
            var sigma2 = _shadowSigma2[slot];
            var sample = Math.Max(0, (error2 / 3) - measurementVariance) / sigma2;
            // Winsorised: one glitch in the take (a marker swapped for a frame) must not say every fill is wild.
            sample = Math.Min(sample, 16 * _ratioMs[b]);
            var count = _ratioCount[b] < _inverse.Length - 1 ? ++_ratioCount[b] : _inverse.Length - 1;
            var own = (c * Buckets) + b;
            var ownCount = _markerCount[own] < MarkerMemorySamples ? ++_markerCount[own] : MarkerMemorySamples;
            // Ratios of means, not means of ratios: a shadow whose donors are very steady (a tiny spread) would
            // otherwise weigh as much as one across a joint, and a gap's fill, whose best donors are often gone,
            // was given an uncertainty two to ten times its error (the tennis serve).
            if (_poolS2[b] <= 0)
            {
                // The first measured sample of this bucket: the prior, in the units of its spread.
                _poolS2[b] = sigma2;
                _poolE2[b] = _ratioMs[b] * sigma2;
            }
            _poolE2[b] += ((sample * sigma2) - _poolE2[b]) * _inverse[count];
            _poolS2[b] += (sigma2 - _poolS2[b]) * _inverse[count];
            _ratioMs[b] = _poolE2[b] / _poolS2[b];
            _markerE2[own] += ((sample * sigma2) - _markerE2[own]) * _inverse[ownCount];
            _markerS2[own] += (sigma2 - _markerS2[own]) * _inverse[ownCount];
            _markerMs[own] = _markerE2[own] / _markerS2[own];
            changed = true;
        }
        if (changed)
        {
            UpdateRatios();
        }
    }

    private void UpdateRatios()
    {
        var running = 0.0;
        for (var b = 0; b < Buckets; b++)
        {
            running = Math.Max(running, Math.Sqrt(_ratioMs[b]));
            _ratio[b] = running;
        }
    }
}
