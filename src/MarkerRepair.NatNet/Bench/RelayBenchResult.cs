using System.Globalization;
using System.Text;
using MarkerRepair.NatNet.Transport.Relay;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// What <see cref="RelayLatencyBench.Run"/> measured, over the measured frames only (warm-up excluded).
/// Every latency in microseconds (<see cref="LatencySummary"/>). Immutable.
/// </summary>
public sealed record RelayBenchResult
{
    /// <summary>Frames per second sent, Hz.</summary>
    public required double RateHz { get; init; }

    /// <summary>Labeled markers per frame.</summary>
    public required int Markers { get; init; }

    /// <summary>Actors (marker sets besides <c>all</c>).</summary>
    public required int Actors { get; init; }

    /// <summary>Measured duration, seconds.</summary>
    public required double Seconds { get; init; }

    /// <summary>Warm-up before measuring, seconds.</summary>
    public required double WarmupSeconds { get; init; }

    /// <summary>True for the stress mode.</summary>
    public required bool Stress { get; init; }

    /// <summary>Bytes of one frame datagram (the largest sent).</summary>
    public required int FrameBytes { get; init; }

    /// <summary>(1) Inside the relay: upstream datagram arrival to the repaired datagram's send (the relay's <see cref="NatNetRelay.Latency"/>).</summary>
    public required LatencySummary RelayInProcess { get; init; }

    /// <summary>(2) Sender to receiver through the relay with the repair processor.</summary>
    public required LatencySummary RelayEndToEnd { get; init; }

    /// <summary>(2) Sender to receiver through the bare forwarder, same sender stream, same run.</summary>
    public required LatencySummary ForwarderEndToEnd { get; init; }

    /// <summary>Measured frames sent to each path.</summary>
    public required long FramesSent { get; init; }

    /// <summary>Measured frames that arrived through the relay.</summary>
    public required long RelayFramesReceived { get; init; }

    /// <summary>Measured frames that arrived through the forwarder.</summary>
    public required long ForwarderFramesReceived { get; init; }

    /// <summary>Frames the relay itself counted as dropped (processor error, encode failure) while measuring.</summary>
    public required long RelayFramesDroppedInside { get; init; }

    /// <summary>Frames the sender sent more than one period late (pacing on a busy machine).</summary>
    public required long SenderLateFrames { get; init; }

    /// <summary>Markers the relay's processor filled, corrected or relabelled while measuring.</summary>
    public required long MarkersRepaired { get; init; }

    /// <summary>Frames the relay's processor repaired while measuring.</summary>
    public required long FramesRepaired { get; init; }

    /// <summary>Measured frames that did not arrive through the relay.</summary>
    public long RelayFramesDropped => FramesSent - RelayFramesReceived;

    /// <summary>Measured frames that did not arrive through the forwarder.</summary>
    public long ForwarderFramesDropped => FramesSent - ForwarderFramesReceived;

    /// <summary>The figures as lines of text (invariant culture).</summary>
    public string ToText()
    {
        var c = CultureInfo.InvariantCulture;
        var b = new StringBuilder();
        b.Append(c, $"relay bench: {RateHz:0.###} Hz, {Markers} markers ({Actors} actor{(Actors == 1 ? "" : "s")}), {FrameBytes} bytes a frame, {Seconds:0.###} s measured after {WarmupSeconds:0.###} s warm-up, NatNet 4.1 on 127.0.0.1{(Stress ? ", stress mode" : "")}").AppendLine();
        b.Append(c, $"relay in-process p50 {RelayInProcess.P50Microseconds:0.0} us, p99 {RelayInProcess.P99Microseconds:0.0} us, max {RelayInProcess.MaxMicroseconds:0.0} us ({RelayInProcess.Count} frames; upstream datagram arrival to repaired datagram send)").AppendLine();
        b.Append(c, $"relay p50 {RelayEndToEnd.P50Microseconds:0.0} us, p99 {RelayEndToEnd.P99Microseconds:0.0} us, max {RelayEndToEnd.MaxMicroseconds:0.0} us (sender to receiver through the repairing relay)").AppendLine();
        b.Append(c, $"forwarder p50 {ForwarderEndToEnd.P50Microseconds:0.0} us, p99 {ForwarderEndToEnd.P99Microseconds:0.0} us, max {ForwarderEndToEnd.MaxMicroseconds:0.0} us (sender to receiver through a bare receive-send forwarder, same run)").AppendLine();
        var p99Ratio = ForwarderEndToEnd.P99Microseconds > 0 ? RelayEndToEnd.P99Microseconds / ForwarderEndToEnd.P99Microseconds : double.NaN;
        b.Append(c, $"relay vs forwarder: p50 {RelayEndToEnd.P50Microseconds - ForwarderEndToEnd.P50Microseconds:+0.0;-0.0;0.0} us, p99 x{p99Ratio:0.00}").AppendLine();
        b.Append(c, $"frames sent {FramesSent} received {RelayFramesReceived} dropped {RelayFramesDropped} (relay; {RelayFramesDroppedInside} dropped inside it)").AppendLine();
        b.Append(c, $"forwarder frames sent {FramesSent} received {ForwarderFramesReceived} dropped {ForwarderFramesDropped}").AppendLine();
        var perFrame = FramesRepaired > 0 ? (double)MarkersRepaired / FramesRepaired : 0;
        b.Append(c, $"markers repaired {MarkersRepaired} over {FramesRepaired} frames ({perFrame:0.0} a frame); sender late frames {SenderLateFrames}").AppendLine();
        return b.ToString();
    }
}
