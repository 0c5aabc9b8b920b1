using System.Net;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Sockets;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>
/// The server's unicast subscribers: the address and port each CONNECT or KEEPALIVE came from, when
/// it was last heard and the bitstream version it asked for. A fixed-capacity table (no allocation
/// when a known client is touched or frames are sent); thread-safe under one lock.
/// </summary>
internal sealed class UnicastClientTable
{
    private readonly Lock _lock = new();
    private readonly Entry[] _entries;
    private int _count;

    public UnicastClientTable(int capacity)
    {
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(capacity);
        _entries = new Entry[capacity];
    }

    public int Capacity => _entries.Length;

    public int Count
    {
        get
        {
            lock (_lock)
            {
                return _count;
            }
        }
    }

    /// <summary>Records that <paramref name="from"/> was heard; adds it when <paramref name="add"/> and unknown.
    /// Returns the outcome.</summary>
    public TouchResult Touch(SocketAddress from, long now, bool add, NatNetVersion version)
    {
        lock (_lock)
        {
            var i = IndexOfLocked(from);
            if (i >= 0)
            {
                _entries[i].LastHeard = now;
                return TouchResult.Known;
            }
            if (!add)
            {
                return TouchResult.Unknown;
            }
            if (_count == _entries.Length)
            {
                return TouchResult.Full;
            }
            _entries[_count++] = new Entry(UdpSockets.Copy(from), UdpSockets.ToEndPoint(from), now, version);
            return TouchResult.Added;
        }
    }

    /// <summary>Sets the bitstream version sent to one client; false when unknown.</summary>
    public bool SetVersion(SocketAddress client, NatNetVersion version)
    {
        lock (_lock)
        {
            var i = IndexOfLocked(client);
            if (i < 0)
            {
                return false;
            }
            _entries[i].Version = version;
            return true;
        }
    }

    /// <summary>The version a client receives; false when unknown.</summary>
    public bool TryGetVersion(SocketAddress client, out NatNetVersion version)
    {
        lock (_lock)
        {
            var i = IndexOfLocked(client);
            version = i >= 0 ? _entries[i].Version : default;
            return i >= 0;
        }
    }

    public bool Remove(SocketAddress client)
    {
        lock (_lock)
        {
            var i = IndexOfLocked(client);
            if (i < 0)
            {
                return false;
            }
            RemoveAtLocked(i);
            return true;
        }
    }

    /// <summary>Drops clients silent for longer than <paramref name="timeoutTicks"/>; calls <paramref name="onDropped"/> for each (under the lock).</summary>
    public int RemoveSilent(long now, long timeoutTicks, Action<IPEndPoint>? onDropped)
    {
        var removed = 0;
        lock (_lock)
        {
            for (var i = _count - 1; i >= 0; i--)
            {
                if (now - _entries[i].LastHeard > timeoutTicks)
                {
                    onDropped?.Invoke(_entries[i].EndPoint);
                    RemoveAtLocked(i);
                    removed++;
                }
            }
        }
        return removed;
    }

    /// <summary>Copies the current clients (for status displays; allocates).</summary>
    public IReadOnlyList<NatNetClientEntry> Snapshot()
    {
        lock (_lock)
        {
            var list = new NatNetClientEntry[_count];
            for (var i = 0; i < _count; i++)
            {
                list[i] = new NatNetClientEntry(_entries[i].EndPoint, _entries[i].Version, _entries[i].LastHeard);
            }
            return list;
        }
    }

    /// <summary>Copies the clients' addresses and versions into the caller's preallocated arrays (at least
    /// <see cref="Capacity"/> long); returns how many. No allocation: the hot path sends outside the lock.</summary>
    public int CopyTo(SocketAddress?[] addresses, NatNetVersion[] versions)
    {
        lock (_lock)
        {
            for (var i = 0; i < _count; i++)
            {
                addresses[i] = _entries[i].Address;
                versions[i] = _entries[i].Version;
            }
            return _count;
        }
    }

    private int IndexOfLocked(SocketAddress address)
    {
        for (var i = 0; i < _count; i++)
        {
            if (_entries[i].Address.Equals(address))
            {
                return i;
            }
        }
        return -1;
    }

    private void RemoveAtLocked(int i)
    {
        _count--;
        _entries[i] = _entries[_count];
        _entries[_count] = default;
    }

    internal enum TouchResult
    {
        Known,
        Added,
        Unknown,
        Full,
    }

    private struct Entry(SocketAddress address, IPEndPoint endPoint, long lastHeard, NatNetVersion version)
    {
        public SocketAddress Address = address;
        public IPEndPoint EndPoint = endPoint;
        public long LastHeard = lastHeard;
        public NatNetVersion Version = version;
    }
}
