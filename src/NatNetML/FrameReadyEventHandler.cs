namespace NatNetML;

/// <summary>The handler of <see cref="NatNetClientML.OnFrameReady"/>; raised on the client's receive thread.
/// <paramref name="data"/> is reused for the next frame: copy what must be kept.</summary>
[System.Diagnostics.CodeAnalysis.SuppressMessage("Naming", "CA1711:Identifiers should not have incorrect suffix", Justification = "The NatNetML name clients are written against.")]
public delegate void FrameReadyEventHandler(FrameOfMocapData data, NatNetClientML client);
