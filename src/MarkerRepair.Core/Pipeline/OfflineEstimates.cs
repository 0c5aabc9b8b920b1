using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// Offline: every estimate of each sample the forward pass did not accept (a gap, or a rejected measurement), and
/// their fusion. The sources: the forward pass (the output as it left it), the backward pass (the same realtime pass
/// over the time-reversed take), the per-marker smoother (<see cref="Filtering.RtsGapSmoother"/>) and the
/// reconstruction from the other markers of the frame (<see cref="PcaGapFiller"/>), each with the standard deviation
/// per axis it states. Only the backward pass's estimates are stored (a slot per sample not accepted); the smoother's
/// are fused as each marker is smoothed (<see cref="Fuse"/>), and the reconstruction's are read where they lie.
/// <para>The fusion is inverse-variance weighting made robust against a source that understates its uncertainty
/// (<see cref="MakeConsistent"/>): while one estimate disagrees with the fusion of the others by more than
/// <see cref="ConsistencyLimit"/> (squared difference per axis over their combined variance), its variance is raised
/// until it disagrees by no more than that. A donor fill whose donors started to move during the gap (a pelvis filled
/// from a swinging thigh) states the spread its donors had before the gap and can be off by ten times it, while the
/// other pass and the reconstruction agree with each other; on the tennis serve, before this test, such fills made the
/// output worse than every single estimate it was blended from. The smoother speaks in the test for the passes' filter
/// estimates, which share its information; they keep their weight in the fusion (left out of it, in the test's first
/// form, the tennis serve's offline spikes at seed 3 came out at 12.9 mm instead of 7.0).</para>
/// Positions metres. Offline only; allocates per take.
/// </summary>
internal sealed class OfflineEstimates
{
    /// <summary>Largest squared difference per axis between an estimate and the fusion of the others, in units of their
    /// combined variance, that leaves its stated uncertainty as it is (2 standard deviations). A larger disagreement
    /// raises the variance just enough to bring it back to this (so the fusion changes continuously as a disagreement
    /// grows through the limit). Measured against 2 and 9 over every offline cell of the tennis serve (seeds 1 to 3), the
    /// synthetic take and the three other shared takes: geometric mean of RMSE relative to the fusion without the test
    /// 0.821 with 4, 0.828 with 2, 0.826 with 9.</summary>
    internal const double ConsistencyLimit = 4.0;

    private readonly int[] _slot;
    private readonly Vec3[] _backward;
    private readonly float[] _backwardSd;
    private readonly SampleProvenance[] _backwardProvenance;
    private Vec3[]? _reconstruction;
    private float[]? _reconstructionSd;
    private double _reconstructionMaxSd;

    /// <summary>Storage for the samples not <paramref name="accepted"/> (frame-major, as <see cref="Take.Positions"/>).</summary>
    public OfflineEstimates(bool[] accepted)
    {
        ArgumentNullException.ThrowIfNull(accepted);
        _slot = new int[accepted.Length];
        var slots = 0;
        for (var i = 0; i < accepted.Length; i++)
        {
            _slot[i] = accepted[i] ? -1 : slots++;
        }
        _backward = new Vec3[slots];
        Array.Fill(_backward, Vec3.Missing);
        _backwardSd = new float[slots];
        _backwardProvenance = new SampleProvenance[slots];
    }

    /// <summary>Keeps the backward pass's estimate of sample <paramref name="index"/> (ignored for an accepted sample, or
    /// one without a position or a finite positive standard deviation).</summary>
    public void SetBackward(int index, Vec3 position, float sdMetres, SampleProvenance provenance)
    {
        var slot = _slot[index];
        if (slot < 0 || !Usable(position, sdMetres))
        {
            return;
        }
        _backward[slot] = position;
        _backwardSd[slot] = sdMetres;
        _backwardProvenance[slot] = provenance;
    }

    /// <summary>The reconstruction's estimates (frame-major, NaN where it has none), used up to
    /// <paramref name="maxSdMetres"/>; the arrays are read, not copied.</summary>
    public void UseReconstruction(Vec3[] estimate, float[] sd, double maxSdMetres)
    {
        ArgumentNullException.ThrowIfNull(estimate);
        ArgumentNullException.ThrowIfNull(sd);
        _reconstruction = estimate;
        _reconstructionSd = sd;
        _reconstructionMaxSd = maxSdMetres;
    }

    /// <summary>
    /// Writes the fusion of sample <paramref name="index"/>'s estimates over <paramref name="output"/> (position,
    /// provenance of the estimate with the most weight, standard deviation as its residual): the forward pass's (the
    /// output's own, with <paramref name="forwardSd"/>), the backward pass's, the smoother's
    /// (<paramref name="smoothed"/>, <paramref name="smoothedSd"/>; <see cref="Vec3.Missing"/> when it has none) and the
    /// reconstruction's. The residual leaves out the passes' filter estimates where the smoother has one (they carry its
    /// information, and counted apart would make the fusion look surer than it is). An accepted sample, or one without
    /// any estimate, is left as it is.
    /// </summary>
    public void Fuse(int index, Take output, float forwardSd, Vec3 smoothed, float smoothedSd, SampleProvenance smoothedProvenance)
    {
        var slot = _slot[index];
        if (slot < 0)
        {
            return;
        }
        var positions = output.Positions;
        var provenance = output.Provenance!;
        Span<Vec3> p = stackalloc Vec3[4];
        Span<double> variance = stackalloc double[4];
        Span<SampleProvenance> source = stackalloc SampleProvenance[4];
        Span<EstimateKind> kind = stackalloc EstimateKind[4];
        var count = 0;
        if (provenance[index] != SampleProvenance.Unavailable && Usable(positions[index], forwardSd))
        {
            Add(ref count, p, variance, source, kind, positions[index], forwardSd, provenance[index], KindOf(provenance[index]));
        }
        if (_backward[slot].IsValid)
        {
            Add(ref count, p, variance, source, kind, _backward[slot], _backwardSd[slot], _backwardProvenance[slot], KindOf(_backwardProvenance[slot]));
        }
        if (Usable(smoothed, smoothedSd))
        {
            Add(ref count, p, variance, source, kind, smoothed, smoothedSd, smoothedProvenance, EstimateKind.Smoother);
        }
        if (_reconstruction is not null && _reconstructionSd![index] <= _reconstructionMaxSd && Usable(_reconstruction[index], _reconstructionSd[index]))
        {
            Add(ref count, p, variance, source, kind, _reconstruction[index], _reconstructionSd[index], SampleProvenance.Reconstructed, EstimateKind.Other);
        }
        if (count == 0)
        {
            return;
        }
        MakeConsistent(p[..count], variance[..count], kind[..count]);
        var smoother = kind[..count].IndexOf(EstimateKind.Smoother) >= 0;
        var sum = Vec3.Zero;
        double weights = 0;
        double voiceWeights = 0;
        var best = 0;
        for (var c = 0; c < count; c++)
        {
            var w = 1.0 / variance[c];
            sum += p[c] * w;
            weights += w;
            if (Votes(kind[c], smoother))
            {
                voiceWeights += w;
            }
            if (variance[c] < variance[best])
            {
                best = c;
            }
        }
        positions[index] = sum * (1.0 / weights);
        provenance[index] = source[best];
        output.Residuals![index] = (float)Math.Sqrt(1.0 / voiceWeights);
    }

    private static bool Usable(Vec3 position, float sdMetres) =>
        position.IsValid && sdMetres > 0 && !float.IsPositiveInfinity(sdMetres);

    private static void Add(ref int count, Span<Vec3> p, Span<double> variance, Span<SampleProvenance> source, Span<EstimateKind> kind,
        Vec3 position, float sd, SampleProvenance provenance, EstimateKind estimateKind)
    {
        p[count] = position;
        variance[count] = (double)sd * sd;
        source[count] = provenance;
        kind[count++] = estimateKind;
    }

    /// <summary>What an estimate comes from, as far as the consistency test cares.</summary>
    internal enum EstimateKind : byte
    {
        /// <summary>A pass's rigid-body, donor or skeleton fill, or the reconstruction from the other markers.</summary>
        Other,

        /// <summary>A pass's filter alone (predicted, or corrected).</summary>
        Filter,

        /// <summary>The smoother: the marker's filter run both ways.</summary>
        Smoother,
    }

    /// <summary>The kind of a pass's estimate from its provenance: predicted and corrected are the filter's (a corrected
    /// one may be the filter combined with a stage's offer, and a predicted one may come from a filter fed with stage
    /// estimates; both are mostly the filter, and classed with it).</summary>
    private static EstimateKind KindOf(SampleProvenance provenance) =>
        provenance is SampleProvenance.Predicted or SampleProvenance.Corrected ? EstimateKind.Filter : EstimateKind.Other;

    /// <summary>
    /// While one of the estimates disagrees with the inverse-variance fusion of the others by more than
    /// <see cref="ConsistencyLimit"/> (squared difference per axis over the sum of the two variances), raises the variance of
    /// the one that disagrees most until its disagreement is the limit. Where the smoother has an estimate, it speaks for the passes' filter
    /// estimates in the test (it is that filter run both ways: counted apart, two of them extrapolating the same way would
    /// outvote the reconstruction), and when it is blamed their variances are raised by the same factor. Needs three
    /// voices: of two, neither can be blamed.
    /// </summary>
    internal static void MakeConsistent(ReadOnlySpan<Vec3> p, Span<double> variance, ReadOnlySpan<EstimateKind> kind)
    {
        var count = p.Length;
        var smoother = kind.IndexOf(EstimateKind.Smoother) >= 0;
        var voices = 0;
        for (var c = 0; c < count; c++)
        {
            if (Votes(kind[c], smoother))
            {
                voices++;
            }
        }
        if (voices < 3)
        {
            return;
        }
        for (var round = 0; round < voices; round++)
        {
            var worst = -1;
            var worstRatio = ConsistencyLimit;
            var worstTarget = 0.0;
            for (var c = 0; c < count; c++)
            {
                if (!Votes(kind[c], smoother))
                {
                    continue;
                }
                var sum = Vec3.Zero;
                double weights = 0;
                for (var o = 0; o < count; o++)
                {
                    if (o != c && Votes(kind[o], smoother))
                    {
                        sum += p[o] * (1.0 / variance[o]);
                        weights += 1.0 / variance[o];
                    }
                }
                var others = 1.0 / weights;
                var square = (p[c] - sum * others).LengthSquared / 3;
                var ratio = square / (variance[c] + others);
                if (ratio > worstRatio)
                {
                    worst = c;
                    worstRatio = ratio;
                    worstTarget = square / ConsistencyLimit - others;
                }
            }
            if (worst < 0)
            {
                return;
            }
            var factor = Math.Max(1, worstTarget / variance[worst]);
            for (var c = 0; c < count; c++)
            {
                if (c == worst || (kind[worst] == EstimateKind.Smoother && kind[c] == EstimateKind.Filter))
                {
                    variance[c] *= factor;
                }
            }
        }
    }

    /// <summary>Whether an estimate of this kind is a voice of the consistency test (and counts for the residual).</summary>
    private static bool Votes(EstimateKind kind, bool smoother) => !(smoother && kind == EstimateKind.Filter);
}
