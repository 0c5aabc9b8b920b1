namespace MarkerRepair.NatNet.Protocol;

/// <summary>A force plate or device in a frame: id and the range of its channels in <see cref="AnalogSection.Channels"/>.</summary>
/// <param name="Id">Force plate or device id.</param>
/// <param name="FirstChannel">Index of its first channel.</param>
/// <param name="ChannelCount">Number of channels.</param>
public readonly record struct AnalogDeviceData(int Id, int FirstChannel, int ChannelCount);
