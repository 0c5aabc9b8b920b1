using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>Test corruptions with a mask of the samples they touched.</summary>
internal static class Corruption
{
    /// <summary>Adds constant-offset spikes of 30 to 150 mm lasting 1 to 10 frames, after the first two seconds.</summary>
    public static bool[] Spikes(Take take, int count, int seed)
    {
        var rng = new Random(seed);
        var mask = new bool[take.Positions.Length];
        var lead = (int)(2 * take.FrameRateHz);
        for (var s = 0; s < count; s++)
        {
            var m = rng.Next(take.MarkerCount);
            var f0 = lead + rng.Next(take.FrameCount - lead - 12);
            var len = 1 + rng.Next(10);
            var magnitude = 0.03 + rng.NextDouble() * 0.12;
            var dir = new Vec3(SyntheticMotion.Gaussian(rng), SyntheticMotion.Gaussian(rng), SyntheticMotion.Gaussian(rng)).Normalized();
            for (var f = f0; f < f0 + len; f++)
            {
                var i = f * take.MarkerCount + m;
                if (mask[i] || !take.Positions[i].IsValid)
                {
                    continue;
                }
                take.Positions[i] += dir * magnitude;
                mask[i] = true;
            }
        }
        return mask;
    }

    /// <summary>Hides one marker for <paramref name="length"/> frames from <paramref name="start"/>.</summary>
    public static void Gap(Take take, int marker, int start, int length)
    {
        for (var f = start; f < start + length && f < take.FrameCount; f++)
        {
            take.Set(f, marker, Vec3.Missing);
        }
    }

    /// <summary>Exchanges two markers' samples for <paramref name="length"/> frames from <paramref name="start"/>.</summary>
    public static void Swap(Take take, int a, int b, int start, int length)
    {
        for (var f = start; f < start + length; f++)
        {
            var pa = take.Get(f, a);
            take.Set(f, a, take.Get(f, b));
            take.Set(f, b, pa);
        }
    }

    /// <summary>The marker nearest to <paramref name="marker"/> at frame <paramref name="frame"/>.</summary>
    public static int Nearest(Take take, int marker, int frame)
    {
        var best = -1;
        var bestDistance = double.MaxValue;
        for (var m = 0; m < take.MarkerCount; m++)
        {
            if (m == marker)
            {
                continue;
            }
            var d = Vec3.Distance(take.Get(frame, marker), take.Get(frame, m));
            if (d < bestDistance)
            {
                bestDistance = d;
                best = m;
            }
        }
        return best;
    }

    /// <summary>Root mean square distance in millimetres between two takes over the masked samples.</summary>
    public static double RmseMm(Take a, Take b, bool[] mask)
    {
        double sum = 0;
        var count = 0;
        for (var i = 0; i < mask.Length; i++)
        {
            if (mask[i])
            {
                sum += (a.Positions[i] - b.Positions[i]).LengthSquared;
                count++;
            }
        }
        return count == 0 ? 0 : Math.Sqrt(sum / count) * 1000;
    }
}
