namespace MarkerRepair.NatNet.Protocol;

/// <summary>A device description (2.11+), e.g. an analog DAQ.</summary>
/// <param name="Id">Device id.</param>
/// <param name="Name">Device name.</param>
/// <param name="SerialNumber">Serial number.</param>
/// <param name="DeviceType">Device type code.</param>
/// <param name="ChannelDataType">Channel data type code.</param>
/// <param name="ChannelNames">Channel names, in frame order.</param>
public sealed record DeviceDescription(int Id, string Name, string SerialNumber, int DeviceType, int ChannelDataType, IReadOnlyList<string> ChannelNames)
    : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.Device;
}
