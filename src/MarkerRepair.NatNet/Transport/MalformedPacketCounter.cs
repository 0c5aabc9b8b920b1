using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport;

/// <summary>
/// Counts rejected datagrams by reason (<see cref="NatNetReadStatus"/>) and remembers the last
/// rejection's description. Thread-safe; <see cref="Count"/> allocates nothing.
/// </summary>
public sealed class MalformedPacketCounter
{
    private readonly long[] _byStatus = new long[Enum.GetValues<NatNetReadStatus>().Length + 1];
    private long _total;
    private NatNetReadResult _last;
    private NatNetMessageId _lastMessageId;

    /// <summary>Rejected datagrams in all.</summary>
    public long Total => Interlocked.Read(ref _total);

    /// <summary>Rejected datagrams with this reason.</summary>
    public long this[NatNetReadStatus status] => (uint)status < (uint)_byStatus.Length ? Interlocked.Read(ref _byStatus[(int)status]) : 0;

    /// <summary>The last rejection (reason, field, byte offset) and the message id it claimed;
    /// a diagnostic snapshot, not synchronised with <see cref="Total"/>.</summary>
    public (NatNetMessageId MessageId, NatNetReadResult Result) Last => (_lastMessageId, _last);

    /// <summary>Counts one rejected datagram.</summary>
    public void Count(NatNetMessageId messageId, NatNetReadResult result)
    {
        var i = (uint)result.Status < (uint)_byStatus.Length ? (int)result.Status : _byStatus.Length - 1;
        Interlocked.Increment(ref _byStatus[i]);
        Interlocked.Increment(ref _total);
        _last = result;
        _lastMessageId = messageId;
    }

    /// <summary>"Truncated=3, InvalidCount=1" (allocates; for status lines and logs).</summary>
    public override string ToString()
    {
        var parts = new List<string>();
        foreach (var status in Enum.GetValues<NatNetReadStatus>())
        {
            var n = this[status];
            if (n > 0)
            {
                parts.Add(string.Create(System.Globalization.CultureInfo.InvariantCulture, $"{status}={n}"));
            }
        }
        return parts.Count == 0 ? "none" : string.Join(", ", parts);
    }
}
