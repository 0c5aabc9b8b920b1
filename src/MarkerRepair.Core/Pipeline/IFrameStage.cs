using MarkerRepair.Core.Frames;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// A stage plugged into a <see cref="RepairSession"/> (relabelling, rigid bodies, skeleton). The session
/// calls <see cref="Process"/> once per frame at the stage's <see cref="Point"/>, on the session's thread,
/// with the frame being repaired and the per-frame <see cref="RepairContext"/> (predictions, verdicts,
/// the fusion point). Implementations own their per-marker state, preallocate it, and allocate nothing per
/// frame. Positions are metres in the source's axes.
/// </summary>
public interface IFrameStage
{
    /// <summary>Where the stage runs.</summary>
    FrameStagePoint Point { get; }

    /// <summary>
    /// Processes one frame. At <see cref="FrameStagePoint.Identify"/> the frame holds the input; at the later
    /// points it holds the filter stage's provisional output (accepted measurements, predictions elsewhere,
    /// with provenance and standard deviation), which the session finalises after the last stage.
    /// </summary>
    void Process(MarkerFrame frame, RepairContext context);

    /// <summary>Forgets all per-marker state (the session restarted: time jumped back).</summary>
    void Reset();
}
