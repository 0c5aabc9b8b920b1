namespace MarkerRepair.NatNet.Protocol;

/// <summary>One analog channel: the range of its samples (sub-frames of this mocap frame) in <see cref="AnalogSection.Samples"/>.</summary>
/// <param name="FirstSample">Index of its first sample.</param>
/// <param name="SampleCount">Number of samples this frame.</param>
public readonly record struct AnalogChannel(int FirstSample, int SampleCount);
