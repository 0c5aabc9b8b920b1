namespace NatNetML;

/// <summary>A force plate in a frame: id and channels (the first <see cref="nChannels"/> of <see cref="ChannelData"/>).</summary>
public sealed class ForcePlateData
{
    /// <summary>Force plate id.</summary>
    public int ID { get; set; }

    /// <summary>Number of channels in use.</summary>
    public int nChannels { get; set; }

    /// <summary>The channels.</summary>
    public AnalogChannelData[] ChannelData { get; set; } = [];
}
