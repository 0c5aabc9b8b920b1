using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation.References;

/// <summary>
/// Causal reference: every missing sample takes the last measured sample before it. Samples before
/// the first measurement stay missing. Positions in any unit; frames uniformly spaced.
/// </summary>
internal static class HoldLast
{
    /// <summary>Copies <paramref name="input"/> to <paramref name="output"/> with the missing samples filled.</summary>
    public static void Fill(ReadOnlySpan<Vec3> input, Span<Vec3> output)
    {
        Guard.SameLength(input, output);
        var last = Vec3.Missing;
        for (var i = 0; i < input.Length; i++)
        {
            if (input[i].IsValid)
            {
                last = input[i];
                output[i] = last;
            }
            else
            {
                output[i] = last;
            }
        }
    }
}
