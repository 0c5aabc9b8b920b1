using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>
/// Synthetic marker motion with known ground truth for the estimator's tests: a body drifting on a slow
/// path, each marker swinging about its offset on two harmonics (limb-like: 0.02 to 0.3 m at 0.4 to 1.6 Hz,
/// peak accelerations up to about 60 m/s^2, speeds up to about 3 m/s), plus white measurement noise.
/// Deterministic for a seed. Independent of the Synthesis folder on purpose.
/// </summary>
internal static class SyntheticMotion
{
    public static string[] Names(int markers)
    {
        var names = new string[markers];
        for (var m = 0; m < markers; m++)
        {
            names[m] = "M" + m.ToString("D2", System.Globalization.CultureInfo.InvariantCulture);
        }
        return names;
    }

    /// <summary>The clean truth (no noise).</summary>
    public static Take Truth(int markers, int frames, double rateHz, int seed, double amplitudeScale = 1.0)
    {
        var rng = new Random(seed);
        var take = new Take(rateHz, 1, Names(markers), frames);
        var offsets = new Vec3[markers];
        var amp1 = new double[markers];
        var amp2 = new double[markers];
        var freq = new double[markers];
        var phase1 = new double[markers];
        var phase2 = new double[markers];
        var dir1 = new Vec3[markers];
        var dir2 = new Vec3[markers];
        for (var m = 0; m < markers; m++)
        {
            offsets[m] = new Vec3(rng.NextDouble() * 0.6 - 0.3, 0.2 + rng.NextDouble() * 1.4, rng.NextDouble() * 0.4 - 0.2);
            var limb = rng.NextDouble();
            amp1[m] = amplitudeScale * (0.02 + 0.28 * limb * limb);
            amp2[m] = amp1[m] * (0.1 + 0.3 * rng.NextDouble());
            freq[m] = 0.4 + 1.2 * rng.NextDouble();
            phase1[m] = rng.NextDouble() * 2 * Math.PI;
            phase2[m] = rng.NextDouble() * 2 * Math.PI;
            dir1[m] = RandomUnit(rng);
            dir2[m] = RandomUnit(rng);
        }
        for (var f = 0; f < frames; f++)
        {
            var t = f / rateHz;
            var root = new Vec3(0.5 * Math.Sin(2 * Math.PI * 0.1 * t), 0.02 * Math.Sin(2 * Math.PI * 1.8 * t), 0.4 * Math.Sin(2 * Math.PI * 0.07 * t + 1));
            for (var m = 0; m < markers; m++)
            {
                var w = 2 * Math.PI * freq[m];
                var p = root + offsets[m]
                    + dir1[m] * (amp1[m] * Math.Sin(w * t + phase1[m]))
                    + dir2[m] * (amp2[m] * Math.Sin(2 * w * t + phase2[m]));
                take.Set(f, m, p);
            }
        }
        return take;
    }

    /// <summary>The truth plus white Gaussian noise of <paramref name="noiseSdMetres"/> per axis.</summary>
    public static Take WithNoise(Take truth, double noiseSdMetres, int seed)
    {
        var rng = new Random(seed);
        var take = truth.Clone();
        for (var i = 0; i < take.Positions.Length; i++)
        {
            var p = take.Positions[i];
            if (p.IsValid)
            {
                take.Positions[i] = p + new Vec3(Gaussian(rng), Gaussian(rng), Gaussian(rng)) * noiseSdMetres;
            }
        }
        return take;
    }

    /// <summary>The first <paramref name="frames"/> frames of a take (positions only).</summary>
    public static Take Truncate(Take take, int frames)
    {
        var t = new Take(take.FrameRateHz, take.FirstFrame, take.MarkerNames, frames);
        Array.Copy(take.Positions, t.Positions, frames * take.MarkerCount);
        return t;
    }

    public static double Gaussian(Random rng)
    {
        var u1 = 1.0 - rng.NextDouble();
        var u2 = rng.NextDouble();
        return Math.Sqrt(-2.0 * Math.Log(u1)) * Math.Cos(2 * Math.PI * u2);
    }

    private static Vec3 RandomUnit(Random rng)
    {
        while (true)
        {
            var v = new Vec3(rng.NextDouble() * 2 - 1, rng.NextDouble() * 2 - 1, rng.NextDouble() * 2 - 1);
            var l = v.Length;
            if (l > 0.1 && l <= 1)
            {
                return v / l;
            }
        }
    }
}
