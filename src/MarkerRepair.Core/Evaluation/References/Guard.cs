using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Evaluation.References;

/// <summary>Argument checks shared by the reference fillers.</summary>
internal static class Guard
{
    public static void SameLength(ReadOnlySpan<Vec3> input, Span<Vec3> output)
    {
        if (input.Length != output.Length)
        {
            throw new ArgumentException($"output has {output.Length} samples, input {input.Length}", nameof(output));
        }
    }
}
