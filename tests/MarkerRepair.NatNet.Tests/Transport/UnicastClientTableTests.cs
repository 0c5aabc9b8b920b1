using System.Net;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Tests.Transport;

public sealed class UnicastClientTableTests
{
    private static SocketAddress At(int port) => new IPEndPoint(IPAddress.Loopback, port).Serialize();

    [Fact]
    public void Touch_AddsOnce_RefusesWhenFull_AndKnowsVersions()
    {
        var table = new UnicastClientTable(2);
        Assert.Equal(UnicastClientTable.TouchResult.Added, table.Touch(At(1000), 0, true, NatNetVersion.V4_1));
        Assert.Equal(UnicastClientTable.TouchResult.Known, table.Touch(At(1000), 5, true, NatNetVersion.V4_1));
        Assert.Equal(UnicastClientTable.TouchResult.Unknown, table.Touch(At(1001), 5, false, NatNetVersion.V4_1));
        Assert.Equal(UnicastClientTable.TouchResult.Added, table.Touch(At(1001), 5, true, NatNetVersion.V3_0));
        Assert.Equal(UnicastClientTable.TouchResult.Full, table.Touch(At(1002), 5, true, NatNetVersion.V4_1));
        Assert.True(table.TryGetVersion(At(1001), out var v));
        Assert.Equal(NatNetVersion.V3_0, v);
        Assert.True(table.SetVersion(At(1001), NatNetVersion.V2_9));
        var addresses = new SocketAddress?[2];
        var versions = new NatNetVersion[2];
        Assert.Equal(2, table.CopyTo(addresses, versions));
        Assert.Contains(NatNetVersion.V2_9, versions);
        Assert.Equal(1001, table.Snapshot().Single(c => c.Version == NatNetVersion.V2_9).EndPoint.Port);
    }

    [Fact]
    public void RemoveSilent_DropsOnlyClientsPastTheTimeout()
    {
        var table = new UnicastClientTable(4);
        table.Touch(At(1), 0, true, NatNetVersion.V4_1);
        table.Touch(At(2), 0, true, NatNetVersion.V4_1);
        table.Touch(At(2), 900, true, NatNetVersion.V4_1);
        var dropped = new List<int>();
        Assert.Equal(1, table.RemoveSilent(1001, 1000, e => dropped.Add(e.Port)));
        Assert.Equal([1], dropped);
        Assert.Equal(1, table.Count);
        Assert.True(table.Remove(At(2)));
        Assert.Equal(0, table.Count);
    }
}
