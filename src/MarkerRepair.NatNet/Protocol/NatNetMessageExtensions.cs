using System.Buffers;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>Encoding helpers shared by every message.</summary>
public static class NatNetMessageExtensions
{
    /// <summary>
    /// Encodes the whole packet into an <see cref="IBufferWriter{T}"/> (asks it for
    /// <see cref="NatNetLimits.MaxPacketBytes"/> bytes and advances by the packet size on success only).
    /// Generic so that struct messages are not boxed.
    /// </summary>
    public static NatNetWriteResult TryWrite<TMessage>(this TMessage message, IBufferWriter<byte> destination, NatNetVersion version)
        where TMessage : INatNetMessage
    {
        ArgumentNullException.ThrowIfNull(destination);
        var span = destination.GetSpan(NatNetLimits.MaxPacketBytes);
        var result = message.TryWrite(span, version);
        if (result.IsSuccess)
        {
            destination.Advance(result.BytesWritten);
        }
        return result;
    }

    /// <summary>Encodes the whole packet into a new array (allocates; for tests and rare messages).</summary>
    public static byte[] ToPacket<TMessage>(this TMessage message, NatNetVersion version)
        where TMessage : INatNetMessage
    {
        var buffer = new byte[NatNetLimits.MaxPacketBytes];
        var result = message.TryWrite(buffer, version);
        if (!result.IsSuccess)
        {
            throw new InvalidOperationException($"cannot encode {message.MessageId} for NatNet {version}: {result}");
        }
        return buffer.AsSpan(0, result.BytesWritten).ToArray();
    }
}
