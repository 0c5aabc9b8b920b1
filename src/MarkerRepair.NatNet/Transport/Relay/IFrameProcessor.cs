using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>
/// Transforms each upstream frame in place before the relay sends it downstream (the repair session
/// plugs in here). Called synchronously on the upstream client's receive thread, one frame at a time;
/// must allocate nothing per frame and should return within a fraction of the frame period. An
/// exception drops that frame (counted) and never ends the relay.
/// </summary>
public interface IFrameProcessor
{
    /// <summary>Repairs <paramref name="frame"/> in place.</summary>
    /// <param name="frame">The decoded upstream frame (the client's reused instance; positions in the stream's
    /// units, Motive default metres, Y-up).</param>
    /// <param name="definitions">The upstream's latest model definitions, or null before they arrive.</param>
    void Process(FrameOfData frame, ModelDefinitionsMessage? definitions);
}
