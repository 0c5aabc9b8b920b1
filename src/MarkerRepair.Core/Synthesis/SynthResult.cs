using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// A synthetic capture: the corrupted take, the clean ground truth (noise and soft-tissue wobble
/// included: what ideal cameras would have measured), the figure that made them and the corruptions
/// applied. Both takes are in metres, Y-up (NatNet convention), <see cref="Take.SourceUnit"/> millimetres.
/// </summary>
/// <param name="Corrupted">The truth with the corruption events applied. Its first markers are the
/// truth's, in the same order; with unlabeled returns, extra <c>Unlabeled NNNN</c> columns follow.</param>
/// <param name="Truth">The clean take.</param>
/// <param name="Figure">Segments, skeleton tree, marker-to-segment mapping and poses.</param>
/// <param name="Events">The corruptions, ordered by start frame.</param>
public sealed record SynthResult(Take Corrupted, Take Truth, SyntheticFigure Figure, IReadOnlyList<CorruptionEvent> Events);
