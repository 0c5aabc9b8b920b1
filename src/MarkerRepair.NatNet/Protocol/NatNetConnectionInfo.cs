using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>The 3.0+ connection info that follows the sender in SERVERINFO.</summary>
/// <param name="HighResClockFrequency">The server's high-resolution clock, in ticks per second (the unit of the frame's three stamps and of echo stamps).</param>
/// <param name="DataPort">The UDP port the server sends frames from/to (1511 by default).</param>
/// <param name="IsMulticast">True when the server streams to a multicast group.</param>
/// <param name="MulticastGroup">The IPv4 multicast group (e.g. 239.255.42.99); <see cref="IPAddress.Any"/> when none.</param>
public readonly record struct NatNetConnectionInfo(long HighResClockFrequency, ushort DataPort, bool IsMulticast, IPAddress MulticastGroup)
{
    internal static NatNetConnectionInfo Read(ref NatNetSpanReader reader)
    {
        var freq = reader.ReadInt64("ServerInfo.HighResClockFrequency");
        var port = reader.ReadUInt16("ServerInfo.DataPort");
        var multicast = reader.ReadByte("ServerInfo.IsMulticast");
        var group = reader.ReadBytes(4, "ServerInfo.MulticastGroup");
        return new NatNetConnectionInfo(freq, port, multicast != 0, reader.Failed ? IPAddress.Any : new IPAddress(group));
    }

    internal void Write(ref NatNetSpanWriter writer)
    {
        writer.WriteInt64(HighResClockFrequency, "ServerInfo.HighResClockFrequency");
        writer.WriteUInt16(DataPort, "ServerInfo.DataPort");
        writer.WriteByte(IsMulticast ? (byte)1 : (byte)0, "ServerInfo.IsMulticast");
        Span<byte> group = stackalloc byte[4];
        var address = MulticastGroup ?? IPAddress.Any;
        if (address.AddressFamily != AddressFamily.InterNetwork || !address.TryWriteBytes(group, out _))
        {
            writer.Fail(NatNetWriteStatus.InvalidValue, "ServerInfo.MulticastGroup");
            return;
        }
        writer.WriteBytes(group, "ServerInfo.MulticastGroup");
    }
}
