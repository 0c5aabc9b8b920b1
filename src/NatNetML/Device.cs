namespace NatNetML;

/// <summary>A device (analog DAQ) definition.</summary>
public sealed class Device : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public Device() => type = (int)DataDescriptorType.eDeviceData;

    /// <summary>Id.</summary>
    public int ID { get; set; }

    /// <summary>Name.</summary>
    public string Name { get; set; } = string.Empty;

    /// <summary>Serial number.</summary>
    public string SerialNumber { get; set; } = string.Empty;

    /// <summary>Device type code.</summary>
    public int DeviceType { get; set; }

    /// <summary>Channel data type code.</summary>
    public int ChannelDataType { get; set; }

    /// <summary>Number of channels.</summary>
    public int ChannelCount { get; set; }

    /// <summary>Channel names.</summary>
    public string[] ChannelNames { get; set; } = [];
}
