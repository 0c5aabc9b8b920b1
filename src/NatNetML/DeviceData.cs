namespace NatNetML;

/// <summary>A device (analog DAQ) in a frame: id and channels (the first <see cref="nChannels"/> of <see cref="ChannelData"/>).</summary>
public sealed class DeviceData
{
    /// <summary>Device id.</summary>
    public int ID { get; set; }

    /// <summary>Number of channels in use.</summary>
    public int nChannels { get; set; }

    /// <summary>The channels.</summary>
    public AnalogChannelData[] ChannelData { get; set; } = [];
}
