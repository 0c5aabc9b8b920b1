using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation.References;

/// <summary>
/// Causal reference: a missing sample is extrapolated from the last two measured samples before it,
/// at their constant velocity (per frame; frames uniformly spaced). With one earlier measurement it is
/// held; with none it stays missing.
/// </summary>
internal static class ConstantVelocity
{
    /// <summary>Copies <paramref name="input"/> to <paramref name="output"/> with the missing samples filled.</summary>
    public static void Fill(ReadOnlySpan<Vec3> input, Span<Vec3> output)
    {
        Guard.SameLength(input, output);
        var last = -1;
        var beforeLast = -1;
        for (var i = 0; i < input.Length; i++)
        {
            if (input[i].IsValid)
            {
                output[i] = input[i];
                beforeLast = last;
                last = i;
            }
            else if (last < 0)
            {
                output[i] = Vec3.Missing;
            }
            else if (beforeLast < 0)
            {
                output[i] = input[last];
            }
            else
            {
                var velocity = (input[last] - input[beforeLast]) / (last - beforeLast);
                output[i] = input[last] + velocity * (i - last);
            }
        }
    }
}
