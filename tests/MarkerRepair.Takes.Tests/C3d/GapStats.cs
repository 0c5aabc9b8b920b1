using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Gap statistics as the shared data README counts them: a gap is a maximal run of missing
/// frames of one marker; interior gaps touch neither the first nor the last frame; the median
/// of interior gap lengths is the lower median.</summary>
internal sealed record GapStats(double MissingFraction, int MarkersWithGaps, int Gaps, int Longest, int InteriorGaps, int InteriorMedian, int InteriorLongest)
{
    public static GapStats Of(Take take)
    {
        var missing = 0L;
        var markersWithGaps = 0;
        var gaps = 0;
        var longest = 0;
        var interior = new List<int>();
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var run = 0;
            var runStart = 0;
            var any = false;
            for (var f = 0; f <= take.FrameCount; f++)
            {
                var isMissing = f < take.FrameCount && !take.IsPresent(f, m);
                if (isMissing)
                {
                    if (run == 0)
                    {
                        runStart = f;
                    }
                    run++;
                    missing++;
                    continue;
                }
                if (run > 0)
                {
                    any = true;
                    gaps++;
                    longest = Math.Max(longest, run);
                    if (runStart > 0 && f < take.FrameCount)
                    {
                        interior.Add(run);
                    }
                    run = 0;
                }
            }
            if (any)
            {
                markersWithGaps++;
            }
        }
        interior.Sort();
        // The README's median is the lower median (for 10 gaps the 5th smallest).
        var median = interior.Count == 0 ? 0 : interior[(interior.Count - 1) / 2];
        var total = (double)take.FrameCount * take.MarkerCount;
        return new GapStats(
            total == 0 ? 0 : missing / total,
            markersWithGaps,
            gaps,
            longest,
            interior.Count,
            median,
            interior.Count == 0 ? 0 : interior[^1]);
    }
}
