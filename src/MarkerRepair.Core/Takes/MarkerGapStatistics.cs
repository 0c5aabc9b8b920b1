namespace MarkerRepair.Core.Takes;

/// <summary>Gap statistics of one marker over a take.</summary>
/// <param name="Marker">The marker label.</param>
/// <param name="MissingFrames">Frames without a value.</param>
/// <param name="Gaps">Runs of consecutive missing frames (leading and trailing runs included).</param>
/// <param name="InteriorGaps">Runs with a measured frame on both sides.</param>
/// <param name="LongestGapFrames">The longest run, in frames.</param>
/// <param name="MissingFraction">MissingFrames / frame count (0..1).</param>
public readonly record struct MarkerGapStatistics(
    string Marker, int MissingFrames, int Gaps, int InteriorGaps, int LongestGapFrames, double MissingFraction)
{
    /// <summary>Computes the statistics of every marker of a take.</summary>
    public static MarkerGapStatistics[] Of(Take take)
    {
        ArgumentNullException.ThrowIfNull(take);
        var result = new MarkerGapStatistics[take.MarkerCount];
        for (var m = 0; m < take.MarkerCount; m++)
        {
            int missing = 0, gaps = 0, interior = 0, longest = 0, run = 0;
            var seenBefore = false;
            for (var f = 0; f < take.FrameCount; f++)
            {
                if (take.IsPresent(f, m))
                {
                    if (run > 0)
                    {
                        gaps++;
                        if (seenBefore)
                        {
                            interior++;
                        }
                        longest = Math.Max(longest, run);
                        run = 0;
                    }
                    seenBefore = true;
                }
                else
                {
                    missing++;
                    run++;
                }
            }
            if (run > 0)
            {
                gaps++;
                longest = Math.Max(longest, run);
            }
            result[m] = new MarkerGapStatistics(
                take.MarkerNames[m], missing, gaps, interior, longest,
                take.FrameCount == 0 ? 0 : (double)missing / take.FrameCount);
        }
        return result;
    }
}
