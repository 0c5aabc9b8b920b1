namespace MarkerRepair.Core.Pipeline;

/// <summary>How a whole take is repaired.</summary>
public enum RepairMode
{
    /// <summary>Strictly causal: the output for frame t depends only on frames up to t (what runs live).</summary>
    Realtime,

    /// <summary>May use the whole take. Currently: the realtime pass plus a Rauch-Tung-Striebel smoother that
    /// fills gaps and replaces rejected samples from both sides; measured clean samples are unchanged.</summary>
    Offline,
}
