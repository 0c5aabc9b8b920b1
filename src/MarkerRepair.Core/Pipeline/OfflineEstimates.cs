using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// Offline: every estimate of each sample the forward pass did not accept (a gap, or a rejected measurement), and
/// their fusion. The sources: the forward pass (the output as it left it), the backward pass (the same realtime pass
/// over the time-reversed take), the per-marker smoother (<see cref="Filtering.RtsGapSmoother"/>) and the
/// reconstruction from the other markers of the frame (<see cref="PcaGapFiller"/>), each with the standard deviation
/// per axis it states.
/// <para>The fusion is inverse-variance weighting made robust against a source that understates its uncertainty
/// (<see cref="MakeConsistent"/>): while one estimate disagrees with the fusion of the others by more than
/// <see cref="ConsistencyLimit"/> (squared difference per axis over their combined variance), its variance is raised
/// until it agrees. A donor fill whose donors started to move during the gap (a pelvis filled from a swinging thigh)
/// states the spread its donors had before the gap and can be off by ten times it, while the other pass and the
/// reconstruction agree with each other; on the tennis serve, before this test, such fills made the output worse than
/// every single estimate it was blended from. The smoother speaks in the test for the passes' filter estimates, which
/// share its information; they keep their weight in the fusion (left out of it, the tennis serve's offline spikes at
/// seed 3 came out at 12.9 mm instead of 7.0).</para>
/// Positions metres. Offline only; allocates per take.
/// </summary>
internal sealed class OfflineEstimates
{
    /// <summary>The backward pass.</summary>
    public const int Backward = 0;

    /// <summary>The per-marker smoother.</summary>
    public const int Smoother = 1;

    /// <summary>The reconstruction from the other markers.</summary>
    public const int Reconstruction = 2;

    private const int Stored = 3;

    /// <summary>Largest squared difference per axis between an estimate and the fusion of the others, in units of their
    /// combined variance, that leaves its stated uncertainty as it is (2 standard deviations).</summary>
    internal const double ConsistencyLimit = 4.0;

    private readonly bool[] _accepted;
    private readonly int[] _slot;
    private readonly Vec3[] _position;
    private readonly float[] _sd;
    private readonly SampleProvenance[] _provenance;
    private readonly int _slots;

    /// <summary>Storage for the samples not <paramref name="accepted"/> (frame-major, as <see cref="Take.Positions"/>).</summary>
    public OfflineEstimates(bool[] accepted)
    {
        ArgumentNullException.ThrowIfNull(accepted);
        _accepted = accepted;
        _slot = new int[accepted.Length];
        var slots = 0;
        for (var i = 0; i < accepted.Length; i++)
        {
            _slot[i] = accepted[i] ? -1 : slots++;
        }
        _slots = slots;
        _position = new Vec3[Stored * slots];
        Array.Fill(_position, Vec3.Missing);
        _sd = new float[Stored * slots];
        _provenance = new SampleProvenance[Stored * slots];
    }

    /// <summary>Keeps source <paramref name="source"/>'s estimate of sample <paramref name="index"/> (ignored for an
    /// accepted sample, or one without a position or a positive standard deviation).</summary>
    public void Set(int source, int index, Vec3 position, float sdMetres, SampleProvenance provenance)
    {
        var slot = _slot[index];
        if (slot < 0 || !position.IsValid || !(sdMetres > 0) || float.IsPositiveInfinity(sdMetres))
        {
            return;
        }
        var k = source * _slots + slot;
        _position[k] = position;
        _sd[k] = sdMetres;
        _provenance[k] = provenance;
    }

    /// <summary>Keeps the reconstruction's estimates (frame-major, NaN where it has none) up to
    /// <paramref name="maxSdMetres"/>.</summary>
    public void SetReconstruction(Vec3[] estimate, float[] sd, double maxSdMetres)
    {
        for (var i = 0; i < _accepted.Length; i++)
        {
            if (_slot[i] >= 0 && sd[i] <= maxSdMetres)
            {
                Set(Reconstruction, i, estimate[i], sd[i], SampleProvenance.Reconstructed);
            }
        }
    }

    /// <summary>
    /// Writes the fusion of each sample's estimates over <paramref name="output"/> (position, provenance of the estimate
    /// with the most weight, standard deviation as its residual). The forward pass's estimate is the output's with
    /// <paramref name="forwardSd"/>. A sample without any estimate keeps the forward pass's output.
    /// </summary>
    public void Fuse(Take input, Take output, float[] forwardSd)
    {
        var positions = output.Positions;
        var provenance = output.Provenance!;
        var residuals = output.Residuals!;
        Span<Vec3> p = stackalloc Vec3[Stored + 1];
        Span<double> variance = stackalloc double[Stored + 1];
        Span<SampleProvenance> source = stackalloc SampleProvenance[Stored + 1];
        Span<EstimateKind> kind = stackalloc EstimateKind[Stored + 1];
        for (var i = 0; i < _accepted.Length; i++)
        {
            var slot = _slot[i];
            if (slot < 0)
            {
                continue;
            }
            var count = 0;
            var fs = forwardSd[i];
            if (positions[i].IsValid && fs > 0 && !float.IsPositiveInfinity(fs) && provenance[i] != SampleProvenance.Unavailable)
            {
                p[count] = positions[i];
                variance[count] = (double)fs * fs;
                kind[count] = KindOf(provenance[i]);
                source[count++] = provenance[i];
            }
            for (var s = 0; s < Stored; s++)
            {
                var k = s * _slots + slot;
                if (!_position[k].IsValid)
                {
                    continue;
                }
                p[count] = _position[k];
                variance[count] = (double)_sd[k] * _sd[k];
                kind[count] = s == Smoother ? EstimateKind.Smoother : KindOf(_provenance[k]);
                source[count++] = _provenance[k];
            }
            if (count == 0)
            {
                continue;
            }
            MakeConsistent(p[..count], variance[..count], kind[..count]);
            var sum = Vec3.Zero;
            double weights = 0;
            var best = 0;
            for (var c = 0; c < count; c++)
            {
                var w = 1.0 / variance[c];
                sum += p[c] * w;
                weights += w;
                if (variance[c] < variance[best])
                {
                    best = c;
                }
            }
            positions[i] = sum * (1.0 / weights);
            provenance[i] = source[best];
            residuals[i] = (float)Math.Sqrt(1.0 / weights);
        }
    }

    /// <summary>What an estimate comes from, for the consistency test.</summary>
    internal enum EstimateKind : byte
    {
        /// <summary>A pass's rigid-body, donor or skeleton fill.</summary>
        Stage,

        /// <summary>A pass's filter alone (predicted, or corrected).</summary>
        Filter,

        /// <summary>The smoother: the marker's filter run both ways.</summary>
        Smoother,

        /// <summary>The reconstruction from the other markers.</summary>
        Reconstruction,
    }

    private static EstimateKind KindOf(SampleProvenance provenance) => provenance switch
    {
        SampleProvenance.Reconstructed => EstimateKind.Reconstruction,
        SampleProvenance.Predicted or SampleProvenance.Corrected => EstimateKind.Filter,
        _ => EstimateKind.Stage,
    };

    /// <summary>
    /// While one of the estimates disagrees with the inverse-variance fusion of the others by more than
    /// <see cref="ConsistencyLimit"/> (squared difference per axis over the sum of the two variances), raises the variance of
    /// the one that disagrees most until it agrees. Where the smoother has an estimate, it speaks for the passes' filter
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
                    worstTarget = square - others;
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

    /// <summary>Whether an estimate of this kind is a voice of the consistency test.</summary>
    private static bool Votes(EstimateKind kind, bool smoother) => !(smoother && kind == EstimateKind.Filter);
}
