namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_CONNECT (0), client to server. NatNet 2.x/3.x: the 264-byte sender block (name, app version,
/// NatNet version). 4.x: the sender block then the connect options (subscribed-data-only flag and the
/// requested bitstream version) and one padding byte. A legacy payload of just a NUL-terminated string
/// ("Ping") is read as a sender with that name and zero versions.
/// </summary>
/// <param name="Sender">The client's name and versions.</param>
/// <param name="Options">The 4.x options; null when the payload has none.</param>
public sealed record ConnectMessage(NatNetSender Sender, NatNetConnectOptions? Options = null) : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.Connect;

    /// <summary>Reads the payload (header already removed); the layout is recognised from its length, not <paramref name="version"/>.</summary>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, out ConnectMessage value, out int consumed)
    {
        _ = version;
        value = null!;
        consumed = 0;
        var reader = new NatNetSpanReader(payload);
        if (payload.Length < NatNetLimits.SenderBytes)
        {
            var name = reader.ReadCString("Connect.Name");
            if (reader.Failed)
            {
                return reader.Result;
            }
            value = new ConnectMessage(new NatNetSender(NatNetText.Decode(name), default, default));
            consumed = reader.Position;
            return NatNetReadResult.Success;
        }
        var sender = NatNetSender.Read(ref reader);
        NatNetConnectOptions? options = null;
        if (!reader.Failed && reader.Remaining >= NatNetConnectOptions.MinimumBytes)
        {
            var subscribed = reader.ReadByte("Connect.SubscribedDataOnly");
            var bitstream = reader.ReadVersion("Connect.BitstreamVersion");
            options = new NatNetConnectOptions(subscribed != 0, bitstream);
            reader.Skip(reader.Remaining, "Connect.Padding");
        }
        if (reader.Failed)
        {
            return reader.Result;
        }
        value = new ConnectMessage(sender, options);
        consumed = reader.Position;
        return NatNetReadResult.Success;
    }

    /// <summary>Writes the packet: the sender block, and for 4.0+ the options (default options when null).</summary>
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version)
    {
        var writer = new NatNetSpanWriter(destination, MessageId);
        Sender.Write(ref writer);
        if (version.IsAtLeast(4, 0))
        {
            var options = Options ?? default;
            writer.WriteByte(options.SubscribedDataOnly ? (byte)1 : (byte)0, "Connect.SubscribedDataOnly");
            writer.WriteVersion(options.BitstreamVersion, "Connect.BitstreamVersion");
            writer.WriteZeros(NatNetConnectOptions.WireBytes - NatNetConnectOptions.MinimumBytes, "Connect.Padding");
        }
        return writer.Finish();
    }
}
