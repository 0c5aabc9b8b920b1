namespace NatNetML;

/// <summary>One analog channel of a force plate or device in a frame: its samples this mocap frame.</summary>
public sealed class AnalogChannelData
{
    /// <summary>Number of samples in use.</summary>
    public int nFrames { get; set; }

    /// <summary>The samples (device units; the array may be longer than <see cref="nFrames"/>).</summary>
    public float[] Values { get; set; } = [];
}
