namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>Counters of a <see cref="NatNetRelay"/>; thread-safe reads.</summary>
public sealed class NatNetRelayStatistics
{
    internal long _framesIn;
    internal long _framesOut;
    internal long _framesDropped;
    internal long _processorErrors;

    /// <summary>Frames decoded from the upstream.</summary>
    public long FramesIn => Interlocked.Read(ref _framesIn);

    /// <summary>Frames sent downstream.</summary>
    public long FramesOut => Interlocked.Read(ref _framesOut);

    /// <summary>Frames not sent: the processor threw, or the frame could not be encoded (too large for one datagram).</summary>
    public long FramesDropped => Interlocked.Read(ref _framesDropped);

    /// <summary>Exceptions thrown by the processor (each dropped its frame).</summary>
    public long ProcessorErrors => Interlocked.Read(ref _processorErrors);
}
