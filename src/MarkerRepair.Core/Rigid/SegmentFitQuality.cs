namespace MarkerRepair.Core.Rigid;

/// <summary>How a segment was posed in the current frame.</summary>
internal enum SegmentFitQuality : byte
{
    /// <summary>Not posed from measurements.</summary>
    None,

    /// <summary>Fewer than three trusted markers, completed by a neighbour's joint, predictions or the rotation prior.</summary>
    Partial,

    /// <summary>Three or more trusted, non-collinear markers.</summary>
    Full,
}
