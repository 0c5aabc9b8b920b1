using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;

namespace MarkerRepair.Core.Rigid;

/// <summary>
/// Which way round two nearby markers sit among the markers rigid with them: for a pair (a, b) and two partners p, q
/// whose distances to both stay constant, the signed volume <c>V = (b - a) . ((p - a) x (q - a))</c> of the
/// tetrahedron they span. Exchanging a and b keeps every distance but flips the sign of V, so it tells the labellings
/// of a mirror-symmetric pair apart (the two wrist markers either side of a forearm, a pair of pelvis markers), where
/// the distances cannot. Per pair closer than <see cref="MaxPairMetres"/> (mean distance), an exponentially weighted
/// mean of V and of V^2 over frames where all four markers were accepted as measured (not exchanged, not relabelled)
/// and the pair moved, with a long memory (about <see cref="MemorySamples"/> samples): a swap the session missed for a
/// couple of seconds must not teach it the exchanged sign. Rigid partners seen only at rest prove nothing (a shoulder
/// marker beside a still upper arm), and a partner that is not rigid shows in the spread of V once the pair moves: a
/// volume outside the range the pair has shown gives no verdict. The pairs are updated in stripes, about 20 rows of the
/// pair table a frame. Metres; preallocated, allocation-free per frame; not thread-safe.
/// </summary>
internal sealed class PairChirality
{
    /// <summary>Pairs further apart than this (mean distance, metres) are not swap candidates and are not followed.</summary>
    internal const double MaxPairMetres = 0.3;

    /// <summary>A partner counts only if its distance to both markers of the pair has spread less than this, metres.</summary>
    internal const double MaxPartnerSdMetres = 0.015;

    /// <summary>Samples the running means remember.</summary>
    internal const int MemorySamples = 500;

    /// <summary>Samples before a pair's sign is used.</summary>
    internal const int MinSamples = 40;

    /// <summary>Least mean^2 / mean-square: the volume kept one sign (a flat group, whose volume is noise, does not).</summary>
    internal const double MinConsistency = 0.5;

    /// <summary>A volume counts as the pair's (or its mirror image) within this fraction of its mean volume ...</summary>
    internal const double MinFraction = 0.25;

    /// <summary>... plus this many standard deviations of it.</summary>
    internal const double SpreadRange = 3;

    private const int RowsPerFrame = 20;

    /// <summary>Only frames where one marker of the pair moves faster than this count (m/s).</summary>
    internal const double MinSpeedMetresPerSecond = 0.3;

    /// <summary>Visits a pair waits after finding no partners before it searches again.</summary>
    private const byte RetryVisits = 50;

    private readonly int _n;
    private readonly PairDistanceStats _pairs;
    private readonly int[] _p;
    private readonly int[] _q;
    private readonly double[] _mean;
    private readonly double[] _meanSquare;
    private readonly int[] _count;
    private readonly byte[] _retry;
    private readonly double[] _inverse;
    private readonly int _stripes;
    private readonly double _minStep;
    private int _stripe;

    public PairChirality(int markers, PairDistanceStats pairs, double frameRateHz)
    {
        _n = markers;
        _minStep = MinSpeedMetresPerSecond / frameRateHz;
        _pairs = pairs;
        var count = pairs.PairCount;
        _p = new int[count];
        _q = new int[count];
        _mean = new double[count];
        _meanSquare = new double[count];
        _count = new int[count];
        _retry = new byte[count];
        _inverse = Filtering.InverseCounts.Table(MemorySamples);
        _stripes = Math.Max(1, (markers + RowsPerFrame - 1) / RowsPerFrame);
        Reset();
    }

    public void Reset()
    {
        Array.Fill(_p, -1);
        Array.Fill(_q, -1);
        Array.Clear(_mean);
        Array.Clear(_meanSquare);
        Array.Clear(_count);
        Array.Clear(_retry);
        _stripe = 0;
    }

    /// <summary>Samples of the pair (a, b) so far (a &lt; b).</summary>
    internal int Samples(int a, int b) => _count[_pairs.Index(a, b)];

    /// <summary>Updates one stripe of rows from this frame's measurements (metres); <paramref name="clean"/> marks the
    /// markers accepted as measured.</summary>
    public void Update(ReadOnlySpan<Vec3> raw, ReadOnlySpan<bool> clean, ReadOnlySpan<Vec3> previous)
    {
        if (previous.IsEmpty)
        {
            return;
        }
        var stripe = _stripe;
        _stripe = stripe + 1 == _stripes ? 0 : stripe + 1;
        for (var a = stripe; a < _n; a += _stripes)
        {
            if (!clean[a])
            {
                continue;
            }
            for (var b = a + 1; b < _n; b++)
            {
                if (!clean[b])
                {
                    continue;
                }
                var k = _pairs.Index(a, b);
                var mean = _pairs.Mean(a, b);
                if (!(mean <= MaxPairMetres))
                {
                    continue;
                }
                if (_p[k] < 0 || !Rigid(a, b, _p[k]) || !Rigid(a, b, _q[k]))
                {
                    // A search over every marker: after a failed one, not again for a while.
                    if (_retry[k] > 0)
                    {
                        _retry[k]--;
                        continue;
                    }
                    Choose(a, b, k);
                    if (_p[k] < 0)
                    {
                        _retry[k] = RetryVisits;
                        continue;
                    }
                }
                var p = _p[k];
                var q = _q[k];
                if (!clean[p] || !clean[q])
                {
                    continue;
                }
                if (!Moving(a, raw, previous) && !Moving(b, raw, previous))
                {
                    // A group at rest shows nothing of how rigid it is: a shoulder marker sits as still beside the upper
                    // arm's as the arm's own do, until the arm moves.
                    continue;
                }
                var v = Volume(raw[a], raw[b], raw[p], raw[q]);
                var c = _count[k] < MemorySamples ? ++_count[k] : MemorySamples;
                var w = _inverse[c];
                _mean[k] += (v - _mean[k]) * w;
                _meanSquare[k] += ((v * v) - _meanSquare[k]) * w;
            }
        }
    }

    /// <summary>
    /// Which labelling of markers <paramref name="i"/> and <paramref name="j"/> their measurements in
    /// <paramref name="raw"/> show, by the sign of their volume with the pair's two partners: negative when it is the
    /// sign the pair has kept, positive when it is flipped (the labels are exchanged), zero when the pair has no
    /// consistent sign, too few samples, or a partner not measured or in doubt.
    /// </summary>
    public int Judge(int i, int j, ReadOnlySpan<Vec3> raw, ReadOnlySpan<MeasurementStatus> status, ReadOnlySpan<bool> doubtful)
    {
        var a = Math.Min(i, j);
        var b = Math.Max(i, j);
        if (a == b)
        {
            return 0;
        }
        var k = _pairs.Index(a, b);
        var p = _p[k];
        var q = _q[k];
        if (p < 0 || _count[k] < MinSamples || !raw[a].IsValid || !raw[b].IsValid)
        {
            return 0;
        }
        if (status[p] == MeasurementStatus.Missing || status[q] == MeasurementStatus.Missing || !raw[p].IsValid || !raw[q].IsValid
            || doubtful[p] || doubtful[q] || !Rigid(a, b, p) || !Rigid(a, b, q))
        {
            return 0;
        }
        var mean = _mean[k];
        var meanSquare = _meanSquare[k];
        if (!(mean * mean >= MinConsistency * meanSquare) || !(meanSquare > 0))
        {
            return 0;
        }
        var v = Volume(raw[a], raw[b], raw[p], raw[q]);
        // The volume must be one the pair has shown, with one sign or the other: one outside that range means the
        // group is changing shape (a partner on a segment that has started to turn), not which way round it is.
        var sd = Math.Sqrt(Math.Max(0, meanSquare - (mean * mean)));
        var allowed = (SpreadRange * sd) + (MinFraction * Math.Abs(mean));
        var own = Math.Abs(v - mean) <= allowed;
        var mirror = Math.Abs(v + mean) <= allowed;
        // Both (a spread too wide to tell the two apart) or neither: no verdict.
        return own == mirror ? 0 : own ? -1 : 1;
    }

    private bool Moving(int m, ReadOnlySpan<Vec3> raw, ReadOnlySpan<Vec3> previous) =>
        previous[m].IsValid && (raw[m] - previous[m]).LengthSquared > _minStep * _minStep;

    private static double Volume(Vec3 a, Vec3 b, Vec3 p, Vec3 q) => Vec3.Dot(b - a, Vec3.Cross(p - a, q - a));

    private bool Rigid(int a, int b, int p) => p >= 0 && _pairs.Sd(a, p) <= MaxPartnerSdMetres && _pairs.Sd(b, p) <= MaxPartnerSdMetres;

    /// <summary>Picks the pair's two partners whose distances to both markers have spread least, and restarts its means
    /// if they are not the ones it had.</summary>
    private void Choose(int a, int b, int k)
    {
        var best = -1;
        var second = -1;
        var bestSpread = double.PositiveInfinity;
        var secondSpread = double.PositiveInfinity;
        for (var p = 0; p < _n; p++)
        {
            if (p == a || p == b)
            {
                continue;
            }
            var spread = Math.Max(_pairs.Sd(a, p), _pairs.Sd(b, p));
            if (!(spread <= MaxPartnerSdMetres))
            {
                continue;
            }
            if (spread < bestSpread)
            {
                second = best;
                secondSpread = bestSpread;
                best = p;
                bestSpread = spread;
            }
            else if (spread < secondSpread)
            {
                second = p;
                secondSpread = spread;
            }
        }
        var p0 = second >= 0 ? best : -1;
        if (p0 == _p[k] && second == _q[k])
        {
            return; // the same partners again (a spread that flickered past the limit): what was learned stands
        }
        _p[k] = p0;
        _q[k] = second;
        _mean[k] = 0;
        _meanSquare[k] = 0;
        _count[k] = 0;
    }
}
