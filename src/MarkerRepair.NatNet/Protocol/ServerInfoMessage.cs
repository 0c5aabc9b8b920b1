namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_SERVERINFO (1), server to client, the answer to CONNECT and DISCOVERY: the sender block
/// (application name, application version, NatNet version) and, for 3.0+, the connection info
/// (clock frequency, data port, multicast flag and group). The sender's NatNet version is the one
/// to negotiate. Reading recognises the connection info from the payload length.
/// </summary>
/// <param name="Sender">The server's name and versions.</param>
/// <param name="ConnectionInfo">The 3.0+ connection info; null when absent (2.x).</param>
public sealed record ServerInfoMessage(NatNetSender Sender, NatNetConnectionInfo? ConnectionInfo = null) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.ServerInfo;

    /// <summary>Reads the payload (header already removed). The layout is recognised from its length, not <paramref name="version"/>.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out ServerInfoMessage value, out int consumed)
    {
        _ = version;
        value = null!;
        consumed = 0;
        var reader = new NatNetSpanReader(payload);
        var sender = NatNetSender.Read(ref reader);
        NatNetConnectionInfo? info = null;
        if (!reader.Failed && reader.Remaining >= NatNetLimits.ConnectionInfoBytes)
        {
            info = NatNetConnectionInfo.Read(ref reader);
        }
        if (reader.Failed)
        {
            return reader.Result;
        }
        value = new ServerInfoMessage(sender, info);
        consumed = reader.Position;
        return NatNetReadResult.Success;
    }

    /// <summary>Writes the packet; for 3.0+ the connection info is written (zeros when null), before 3.0 it is left out.</summary>
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        Sender.Write(ref writer);
        if (version.IsAtLeast(3, 0))
        {
            var info = ConnectionInfo ?? new NatNetConnectionInfo(0, 0, false, System.Net.IPAddress.Any);
            info.Write(ref writer);
        }
        return writer.Finish();
    }
}
