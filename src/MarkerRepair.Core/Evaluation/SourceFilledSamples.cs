using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// Finds the samples of a ground-truth take that the system which recorded it had gap-filled by linear interpolation:
/// a moving marker's sample on the straight line through its two neighbours, to within
/// <see cref="MaxSecondDifferenceMetres"/>. A real measurement of a moving marker is never that exactly on the line
/// (its noise alone, a tenth of a millimetre or more, puts it off), so these are not measurements: changing one is not
/// changing a clean sample. On the shared tennis serve, 69 of 42,510 samples (mostly the racket arm's wrist and
/// forearm, in frames of 5 to 10 m/s where the straight line cuts the arm's curve by up to 60 mm); on the synthetic take
/// and the other shared kineticstoolkit takes, none; on walkingOptiTrack, 730 (Motive's own fills).
/// </summary>
internal static class SourceFilledSamples
{
    /// <summary>Largest |x(t-1) - 2 x(t) + x(t+1)| of an interpolated sample, metres (0.02 mm: float storage of a
    /// straight line, far below any capture's noise).</summary>
    public const double MaxSecondDifferenceMetres = 2e-5;

    /// <summary>Least step from the previous frame for the test to apply, metres: a marker at rest may sit still to
    /// within float precision in a synthetic take without having been filled.</summary>
    public const double MinStepMetres = 0.002;

    /// <summary>Per sample (frame-major, as <see cref="Take.Positions"/>): true for a sample the source interpolated.</summary>
    public static bool[] Find(Take take)
    {
        ArgumentNullException.ThrowIfNull(take);
        var n = take.MarkerCount;
        var positions = take.Positions;
        var mask = new bool[positions.Length];
        for (var f = 1; f + 1 < take.FrameCount; f++)
        {
            for (var m = 0; m < n; m++)
            {
                var before = positions[((f - 1) * n) + m];
                var at = positions[(f * n) + m];
                var after = positions[((f + 1) * n) + m];
                if (!before.IsValid || !at.IsValid || !after.IsValid)
                {
                    continue;
                }
                var secondDifference = Vec3.Distance(before + after, at * 2.0);
                mask[(f * n) + m] = secondDifference < MaxSecondDifferenceMetres && Vec3.Distance(at, before) > MinStepMetres;
            }
        }
        return mask;
    }
}
