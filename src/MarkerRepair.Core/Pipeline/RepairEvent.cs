namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// One event of a repair, for the report: what happened, to which marker (index in the layout), at
/// which frame number. Value type; events are written into a preallocated buffer, never allocated per frame.
/// </summary>
/// <param name="Kind">What happened.</param>
/// <param name="Marker">Marker index in the session's layout (-1 for session-wide events).</param>
/// <param name="FrameNumber">The source frame number.</param>
/// <param name="OtherMarker">The partner marker of a swap, else -1.</param>
/// <param name="Frames">A length in frames where the kind defines one (gap, run, swap), else 0.</param>
public readonly record struct RepairEvent(RepairEventKind Kind, int Marker, long FrameNumber, int OtherMarker, int Frames);
