using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// How constant the distance between every pair of markers has recently been: per pair an exponentially
/// weighted mean of the distance and of its square over frames where both markers were trusted, with a time
/// constant of <c>windowSeconds</c>. The pairs are updated in stripes (pair index modulo the stripe count,
/// one stripe per frame) so that each pair is sampled at about <c>sampleRateHz</c> whatever the frame rate;
/// a pair's statistics freeze while either marker is hidden. The shortest and longest distance ever seen are kept too
/// (the range the body has shown it allows). Metres. Preallocated, allocation-free per frame;
/// not thread-safe.
/// </summary>
internal sealed class PairDistanceStats
{
    private readonly double[] _mean;
    private readonly double[] _meanSquare;
    private readonly int[] _count;
    private readonly double[] _min;
    private readonly double[] _max;
    private readonly int[] _rowStart;
    private readonly int[] _first;
    private readonly int[] _second;
    private readonly int _stripes;
    private readonly int _memory;
    private readonly double[] _inverse;
    private int _stripe;

    /// <summary>Creates the statistics of <paramref name="markers"/> markers at <paramref name="frameRateHz"/>.</summary>
    public PairDistanceStats(int markers, double frameRateHz, double windowSeconds, double sampleRateHz)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(markers);
        if (!(frameRateHz > 0) || !(windowSeconds > 0) || !(sampleRateHz > 0))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), "rates and window must be positive");
        }
        var pairs = markers * (markers - 1) / 2;
        _mean = new double[pairs];
        _meanSquare = new double[pairs];
        _count = new int[pairs];
        _min = new double[pairs];
        _max = new double[pairs];
        _rowStart = new int[markers];
        _first = new int[pairs];
        _second = new int[pairs];
        for (int i = 0, p = 0; i < markers; i++)
        {
            _rowStart[i] = p - i - 1; // pair (i, j > i) is _rowStart[i] + j
            for (var j = i + 1; j < markers; j++, p++)
            {
                _first[p] = i;
                _second[p] = j;
            }
        }
        _stripes = Math.Max(1, (int)Math.Round(frameRateHz / sampleRateHz));
        _memory = Math.Max(1, (int)Math.Round(windowSeconds * frameRateHz / _stripes));
        MinSamples = Math.Max(3, _memory / 4);
        _inverse = Filtering.InverseCounts.Table(_memory);
        Array.Fill(_min, double.PositiveInfinity);
        Array.Fill(_max, double.NegativeInfinity);
    }

    /// <summary>Samples each pair counts before its statistics are used (a quarter of the window).</summary>
    public int MinSamples { get; }

    /// <summary>Updates one stripe of pairs from the positions of this frame (metres); only pairs of two trusted markers.</summary>
    public void Update(ReadOnlySpan<Vec3> positions, ReadOnlySpan<bool> trusted)
    {
        var stripe = _stripe;
        _stripe = stripe + 1 == _stripes ? 0 : stripe + 1;
        for (var p = stripe; p < _mean.Length; p += _stripes)
        {
            var i = _first[p];
            var j = _second[p];
            if (!trusted[i] || !trusted[j])
            {
                continue;
            }
            var d = (positions[j] - positions[i]).Length;
            var c = _count[p] < _memory ? ++_count[p] : _memory;
            var k = _inverse[c];
            _mean[p] += (d - _mean[p]) * k;
            _meanSquare[p] += (d * d - _meanSquare[p]) * k;
            if (d < _min[p])
            {
                _min[p] = d;
            }
            if (d > _max[p])
            {
                _max[p] = d;
            }
        }
    }

    /// <summary>Samples in the statistics of the pair.</summary>
    public int Count(int i, int j) => i == j ? 0 : _count[Index(i, j)];

    /// <summary>Standard deviation of the pair's distance, metres; NaN with fewer than <see cref="MinSamples"/> samples.</summary>
    public double Sd(int i, int j)
    {
        if (i == j)
        {
            return double.NaN;
        }
        var p = Index(i, j);
        if (_count[p] < MinSamples)
        {
            return double.NaN;
        }
        var m = _mean[p];
        return Math.Sqrt(Math.Max(0, _meanSquare[p] - (m * m)));
    }

    /// <summary>Mean distance of the pair, metres; NaN with fewer than <see cref="MinSamples"/> samples.</summary>
    public double Mean(int i, int j)
    {
        if (i == j)
        {
            return double.NaN;
        }
        var p = Index(i, j);
        return _count[p] < MinSamples ? double.NaN : _mean[p];
    }

    /// <summary>The shortest and longest distance of the pair seen since the start, metres; false with fewer than
    /// <see cref="MinSamples"/> samples.</summary>
    public bool TryRange(int i, int j, out double min, out double max)
    {
        min = max = double.NaN;
        if (i == j)
        {
            return false;
        }
        var p = Index(i, j);
        if (_count[p] < MinSamples)
        {
            return false;
        }
        min = _min[p];
        max = _max[p];
        return true;
    }

    /// <summary>Forgets everything.</summary>
    public void Reset()
    {
        Array.Fill(_min, double.PositiveInfinity);
        Array.Fill(_max, double.NegativeInfinity);
        Array.Clear(_mean);
        Array.Clear(_meanSquare);
        Array.Clear(_count);
        _stripe = 0;
    }

    /// <summary>The index of the pair (<paramref name="i"/>, <paramref name="j"/>), i != j, in 0 .. <see cref="PairCount"/>:
    /// the layout other per-pair tables share.</summary>
    internal int Index(int i, int j) => i < j ? _rowStart[i] + j : _rowStart[j] + i;

    /// <summary>Number of marker pairs, n (n - 1) / 2.</summary>
    internal int PairCount => _mean.Length;
}
