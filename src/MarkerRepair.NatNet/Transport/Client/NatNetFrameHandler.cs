using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// Receives each decoded frame, synchronously on the client's receive thread. <paramref name="frame"/> is
/// the client's one reused instance: it is overwritten by the next frame, so copy
/// (<see cref="FrameOfData.CopyFrom"/>) what must outlive the call. The handler may modify it (the relay
/// repairs in place). Must not block for long: the next datagram waits.
/// </summary>
public delegate void NatNetFrameHandler(FrameOfData frame, in NatNetFrameTiming timing);
