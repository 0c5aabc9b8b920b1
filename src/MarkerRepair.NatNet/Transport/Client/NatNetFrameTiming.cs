namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// When a frame was captured, sent and received, all in ticks of the client's <see cref="TimeProvider"/>
/// (Stopwatch ticks with <see cref="TimeProvider.System"/>; <see cref="TicksPerSecond"/> per second).
/// Capture and transmit times are the server's stamps converted through the echo clock sync; they are 0
/// when the server sent none (NatNet before 3.0) or the clocks are not synchronised yet.
/// </summary>
/// <param name="ReceiveTimestamp">When the datagram was taken from the socket.</param>
/// <param name="CaptureTimestamp">Camera mid-exposure, local ticks; 0 when unknown.</param>
/// <param name="TransmitTimestamp">When the server sent the frame, local ticks; 0 when unknown.</param>
/// <param name="TicksPerSecond">Ticks per second of the three stamps.</param>
public readonly record struct NatNetFrameTiming(long ReceiveTimestamp, long CaptureTimestamp, long TransmitTimestamp, long TicksPerSecond)
{
    /// <summary>True when <see cref="CaptureTimestamp"/> is known.</summary>
    public bool HasCaptureTime => CaptureTimestamp != 0;

    /// <summary>From capture to receive, milliseconds; NaN when the capture time is unknown.</summary>
    public double CaptureToReceiveMilliseconds => HasCaptureTime
        ? (ReceiveTimestamp - CaptureTimestamp) * 1000.0 / TicksPerSecond
        : double.NaN;

    /// <summary>From the server's send to receive (network transit), milliseconds; NaN when unknown.</summary>
    public double TransitMilliseconds => TransmitTimestamp != 0
        ? (ReceiveTimestamp - TransmitTimestamp) * 1000.0 / TicksPerSecond
        : double.NaN;
}
