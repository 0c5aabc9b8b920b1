namespace MarkerRepair.Core.Pipeline;

/// <summary>What a <see cref="RepairEvent"/> reports.</summary>
public enum RepairEventKind : byte
{
    /// <summary>A tracked marker stopped being measured (first missing frame).</summary>
    GapStart,

    /// <summary>A marker is measured again; <see cref="RepairEvent.Frames"/> is the gap's length in frames.</summary>
    GapEnd,

    /// <summary>A marker's prediction passed the horizon (MaxGapFrames or MaxSdMetres): it is now unavailable.</summary>
    HorizonExceeded,

    /// <summary>A measurement was rejected as a jump (first frame of a run of rejections).</summary>
    Jump,

    /// <summary>A run of rejected measurements ended: the measurement fits the prediction again, or is back within half
    /// the previous one's distance from it, or left the run's own track and the partners' distances back it (then a
    /// <see cref="JumpAcquitted"/> follows); <see cref="RepairEvent.Frames"/> is the run's length.</summary>
    JumpEnd,

    /// <summary>A run of rejected measurements was accepted as real motion; <see cref="RepairEvent.Frames"/> is the
    /// run's length including this frame (the frames before it were replaced by predictions).</summary>
    Reacquired,

    /// <summary>A jump that the gate let through (it was within the gate's floor) was recognised when the marker
    /// came back to the track it had before; <see cref="RepairEvent.Frames"/> is how many frames before this one
    /// it lasted. Realtime passed those frames through (it cannot revise the past); offline replaces them.</summary>
    LateJump,

    /// <summary>A run of rejected measurements that stayed consistent for <c>AcceptStepAfterFrames</c> frames (too long
    /// for a spike) was accepted as the marker's new track; <see cref="RepairEvent.Frames"/> is the run's length.</summary>
    StepAccepted,

    /// <summary>Two markers' labels were found exchanged and swapped back; <see cref="RepairEvent.OtherMarker"/> is the partner.</summary>
    SwapStart,

    /// <summary>Two markers' labels are no longer exchanged; <see cref="RepairEvent.Frames"/> is how long the swap lasted.</summary>
    SwapEnd,

    /// <summary>The session restarted (time went backwards or did not advance); marker is -1.</summary>
    Reset,

    /// <summary>A later stage (rigid body, skeleton) rejected a measurement the filter had accepted.</summary>
    StageRejected,

    /// <summary>A measurement that failed the jump test was accepted because the distances to the marker's steadiest
    /// partners in this frame back it and refute the prediction (a sudden acceleration the filter missed); the filter
    /// restarts on it.</summary>
    JumpAcquitted,
}
