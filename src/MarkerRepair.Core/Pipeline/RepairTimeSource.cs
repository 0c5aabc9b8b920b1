namespace MarkerRepair.Core.Pipeline;

/// <summary>Where a session takes each frame's time step from.</summary>
public enum RepairTimeSource
{
    /// <summary>dt = (frame number - previous frame number) / frame rate: exact for takes and for Motive's
    /// frame counter; a dropped frame is a step of two frames.</summary>
    FrameNumbers,

    /// <summary>dt = timestamp - previous timestamp (seconds); for sources whose frame numbers are not a clock.</summary>
    Timestamps,
}
