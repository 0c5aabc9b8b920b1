using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation.References;

/// <summary>
/// Offline reference: a missing sample lies on the straight line between the measured samples on either
/// side of its gap. Gaps at the start or end of the track (one side only) stay missing.
/// </summary>
internal static class LinearInterpolation
{
    /// <summary>Copies <paramref name="input"/> to <paramref name="output"/> with the interior gaps filled.</summary>
    public static void Fill(ReadOnlySpan<Vec3> input, Span<Vec3> output)
    {
        Guard.SameLength(input, output);
        var previous = -1;
        for (var i = 0; i < input.Length; i++)
        {
            if (!input[i].IsValid)
            {
                continue;
            }
            output[i] = input[i];
            if (previous >= 0 && i - previous > 1)
            {
                var a = input[previous];
                var b = input[i];
                var span = i - previous;
                for (var k = previous + 1; k < i; k++)
                {
                    output[k] = a + (b - a) * ((double)(k - previous) / span);
                }
            }
            else if (previous < 0)
            {
                output[..i].Fill(Vec3.Missing);
            }
            previous = i;
        }
        output[(previous + 1)..].Fill(Vec3.Missing);
    }
}
