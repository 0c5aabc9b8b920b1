namespace MarkerRepair.Core.Synthesis;

/// <summary>What a <see cref="CorruptionEvent"/> did to the synthetic capture.</summary>
public enum CorruptionKind
{
    /// <summary>One marker hidden (its samples missing).</summary>
    Occlusion,

    /// <summary>Every marker of one segment hidden together.</summary>
    SegmentOcclusion,

    /// <summary>One marker displaced by a constant offset (a jump, a ghost taking its label).</summary>
    Spike,

    /// <summary>Two nearby markers exchanged (each column holds the other marker).</summary>
    Swap,

    /// <summary>A marker lost its label: hidden in its own column, it returns as an unlabeled marker
    /// in an extra <c>Unlabeled NNNN</c> column of the corrupted take.</summary>
    UnlabeledReturn,
}
