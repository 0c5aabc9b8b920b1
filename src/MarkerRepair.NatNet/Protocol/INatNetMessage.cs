namespace MarkerRepair.NatNet.Protocol;

/// <summary>A NatNet message that can encode itself as one whole packet (header plus payload).</summary>
public interface INatNetMessage
{
    /// <summary>The message id written in the header.</summary>
    NatNetMessageId MessageId { get; }

    /// <summary>
    /// Encodes the whole packet into <paramref name="destination"/> for the negotiated <paramref name="version"/>.
    /// Never throws on bad content: returns the reason. A payload over <see cref="NatNetLimits.MaxPayloadBytes"/>
    /// is reported as <see cref="NatNetWriteStatus.PayloadTooLarge"/>.
    /// </summary>
    NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version);
}
