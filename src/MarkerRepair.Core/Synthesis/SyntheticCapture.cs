using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// Generates synthetic optical motion capture with ground truth: an adult figure of 13 rigid segments
/// carrying 41 markers with Motive Baseline-like labels (3 or 4 per segment), walking with arm swing,
/// standing and reaching, turning; skin-like noise and soft-tissue wobble; and a corrupted copy with
/// occlusions, spikes, swaps and optionally unlabeled returns. Positions in metres, Y-up, right-handed
/// (NatNet convention). Deterministic: the output depends only on the options (its own xoshiro256**
/// generator, independent streams for motion, wobble, noise and corruption). Thread-safe (no shared state).
/// </summary>
public static class SyntheticCapture
{
    private const ulong MotionStream = 1;
    private const ulong WobbleStream = 2;
    private const ulong NoiseStream = 3;
    private const ulong CorruptionStream = 4;

    /// <summary>The figure's description (segments, tree, markers, groups) without any frames.</summary>
    /// <param name="markerPrefix">Prefix of the marker labels, e.g. <c>Skeleton:</c>.</param>
    public static SyntheticFigure DescribeFigure(string markerPrefix = "Skeleton:")
    {
        ArgumentNullException.ThrowIfNull(markerPrefix);
        return new SyntheticFigure(markerPrefix, 0, null, null);
    }

    /// <summary>Generates a take, its truth, the figure and the corruption events.</summary>
    /// <exception cref="ArgumentOutOfRangeException">An option is out of range (the message names it).</exception>
    public static SynthResult Generate(SynthOptions options)
    {
        ArgumentNullException.ThrowIfNull(options);
        Validate(options);
        var rate = options.RateHz;
        var frames = (int)Math.Round(options.Seconds * rate, MidpointRounding.AwayFromZero);
        var definition = FigureDefinition.Markers;
        var segmentCount = FigureDefinition.SegmentCount;
        var names = new string[definition.Count];
        for (var m = 0; m < names.Length; m++)
        {
            names[m] = options.MarkerPrefix + definition[m].Name;
        }

        var truth = new Take(rate, 0, names, frames)
        {
            SourceUnit = LengthUnit.Millimetres,
            UpAxis = UpAxis.Y,
        };
        var motion = new FigureMotion(Xoshiro256.ForStream(options.Seed, MotionStream), options.Seconds);
        var wobble = BuildWobble(Xoshiro256.ForStream(options.Seed, WobbleStream), names.Length);
        var noise = Xoshiro256.ForStream(options.Seed, NoiseStream);
        var wobbleAxisMetres = options.SoftTissueMm / 1000.0 / Math.Sqrt(3.0);
        var noiseMetres = options.NoiseMm / 1000.0;

        var origins = options.IncludePoses ? new Vec3[frames * segmentCount] : null;
        var rotations = options.IncludePoses ? new Quat[frames * segmentCount] : null;
        Span<Quat> rot = stackalloc Quat[segmentCount];
        Span<Vec3> org = stackalloc Vec3[segmentCount];
        for (var f = 0; f < frames; f++)
        {
            var t = f / rate;
            motion.Step(t, f == 0 ? 0 : 1.0 / rate, rot, org);
            if (origins is not null && rotations is not null)
            {
                org.CopyTo(origins.AsSpan(f * segmentCount, segmentCount));
                rot.CopyTo(rotations.AsSpan(f * segmentCount, segmentCount));
            }
            var row = truth.Frame(f);
            for (var m = 0; m < row.Length; m++)
            {
                var d = definition[m];
                var p = org[d.Segment] + rot[d.Segment].Rotate(d.OffsetMetres);
                if (wobbleAxisMetres > 0)
                {
                    p += new Vec3(wobble[3 * m].At(t), wobble[3 * m + 1].At(t), wobble[3 * m + 2].At(t)) * wobbleAxisMetres;
                }
                // Noise is always drawn so that the noise stream does not depend on NoiseMm.
                var n = new Vec3(noise.NextGaussian(), noise.NextGaussian(), noise.NextGaussian());
                row[m] = p + n * noiseMetres;
            }
        }

        var figure = new SyntheticFigure(options.MarkerPrefix, options.IncludePoses ? frames : 0, origins, rotations);
        if (!options.Corrupt)
        {
            return new SynthResult(truth, truth, figure, []);
        }
        var (corrupted, events) = new Corruptor(truth, figure, options, Xoshiro256.ForStream(options.Seed, CorruptionStream)).Run();
        return new SynthResult(corrupted, truth, figure, events);
    }

    private static SmoothSignal[] BuildWobble(Xoshiro256 rng, int markers)
    {
        var signals = new SmoothSignal[3 * markers];
        for (var i = 0; i < signals.Length; i++)
        {
            signals[i] = new SmoothSignal(rng, 0.3, 1.5, 2);
        }
        return signals;
    }

    private static void Validate(SynthOptions options)
    {
        var o = options;
        Positive(o.Seconds, nameof(SynthOptions.Seconds));
        Positive(o.RateHz, nameof(SynthOptions.RateHz));
        NonNegative(o.NoiseMm, nameof(SynthOptions.NoiseMm));
        NonNegative(o.SoftTissueMm, nameof(SynthOptions.SoftTissueMm));
        NonNegative(o.CleanLeadSeconds, nameof(SynthOptions.CleanLeadSeconds));
        NonNegative(o.OcclusionsPerMinute, nameof(SynthOptions.OcclusionsPerMinute));
        NonNegative(o.SegmentOcclusionsPerMinute, nameof(SynthOptions.SegmentOcclusionsPerMinute));
        NonNegative(o.SpikesPerMinute, nameof(SynthOptions.SpikesPerMinute));
        NonNegative(o.SwapsPerMinute, nameof(SynthOptions.SwapsPerMinute));
        NonNegative(o.UnlabeledReturnsPerMinute, nameof(SynthOptions.UnlabeledReturnsPerMinute));
        Positive(o.MinOcclusionSeconds, nameof(SynthOptions.MinOcclusionSeconds));
        Ordered(o.MinOcclusionSeconds, o.MaxOcclusionSeconds, nameof(SynthOptions.MaxOcclusionSeconds));
        Positive(o.MinSpikeMm, nameof(SynthOptions.MinSpikeMm));
        Ordered(o.MinSpikeMm, o.MaxSpikeMm, nameof(SynthOptions.MaxSpikeMm));
        Positive(o.MinSpikeFrames, nameof(SynthOptions.MinSpikeFrames));
        Ordered(o.MinSpikeFrames, o.MaxSpikeFrames, nameof(SynthOptions.MaxSpikeFrames));
        Positive(o.MinSwapSeconds, nameof(SynthOptions.MinSwapSeconds));
        Ordered(o.MinSwapSeconds, o.MaxSwapSeconds, nameof(SynthOptions.MaxSwapSeconds));
        Positive(o.MaxSwapDistanceMetres, nameof(SynthOptions.MaxSwapDistanceMetres));
        if (o.MarkerPrefix is null)
        {
            throw new ArgumentNullException(nameof(options), "SynthOptions.MarkerPrefix is null");
        }
        if (o.Seconds * o.RateHz > int.MaxValue / 64.0)
        {
            throw new ArgumentOutOfRangeException(nameof(options), o.Seconds, "SynthOptions.Seconds: take too long for one in-memory take");
        }

        void Positive(double value, string name)
        {
            if (!(value > 0) || !double.IsFinite(value))
            {
                throw new ArgumentOutOfRangeException(nameof(options), value, $"SynthOptions.{name} must be positive and finite");
            }
        }

        void NonNegative(double value, string name)
        {
            if (!(value >= 0) || !double.IsFinite(value))
            {
                throw new ArgumentOutOfRangeException(nameof(options), value, $"SynthOptions.{name} must be zero or positive and finite");
            }
        }

        void Ordered(double min, double max, string name)
        {
            if (!(max >= min) || !double.IsFinite(max))
            {
                throw new ArgumentOutOfRangeException(nameof(options), max, string.Create(CultureInfo.InvariantCulture, $"SynthOptions.{name} must be finite and at least the minimum ({min})"));
            }
        }
    }
}
