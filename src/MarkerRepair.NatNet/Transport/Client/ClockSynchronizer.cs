namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>
/// Estimates the offset between the server's high-resolution clock (frequency from SERVERINFO) and
/// the local clock from echo request/response pairs: the local send and receive times bracket the
/// server's stamp, so each pair gives an offset (server time minus the local midpoint) with an error
/// of at most half its round trip. Of the last <c>window</c> pairs, the one with the shortest round
/// trip is used. Thread-safe (a lock; no allocation after construction).
/// </summary>
internal sealed class ClockSynchronizer
{
    private readonly Lock _lock = new();
    private readonly long _localFrequency;
    private readonly double[] _rttSeconds;
    private readonly double[] _offsetSeconds;
    private int _next;
    private int _filled;
    private long _serverFrequency;
    private double _bestOffset;
    private double _bestRtt = double.NaN;

    public ClockSynchronizer(long localFrequency, int window = 16)
    {
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(localFrequency);
        _localFrequency = localFrequency;
        _rttSeconds = new double[window];
        _offsetSeconds = new double[window];
    }

    /// <summary>Ticks per second of the server clock (0 until SERVERINFO told us).</summary>
    public long ServerFrequency
    {
        get
        {
            lock (_lock)
            {
                return _serverFrequency;
            }
        }
    }

    /// <summary>True once a pair has been accepted after the server's frequency was known.</summary>
    public bool IsSynchronized
    {
        get
        {
            lock (_lock)
            {
                return _filled > 0;
            }
        }
    }

    /// <summary>Round trip of the pair in use, seconds (NaN before the first).</summary>
    public double RoundTripSeconds
    {
        get
        {
            lock (_lock)
            {
                return _bestRtt;
            }
        }
    }

    /// <summary>Server clock minus local clock, seconds.</summary>
    public double OffsetSeconds
    {
        get
        {
            lock (_lock)
            {
                return _bestOffset;
            }
        }
    }

    /// <summary>Sets the server's clock frequency; a different value forgets every sample.</summary>
    public void SetServerFrequency(long ticksPerSecond)
    {
        lock (_lock)
        {
            if (ticksPerSecond == _serverFrequency)
            {
                return;
            }
            _serverFrequency = ticksPerSecond;
            ResetLocked();
        }
    }

    /// <summary>Forgets every sample (the server restarted: its clock may have jumped).</summary>
    public void Reset()
    {
        lock (_lock)
        {
            ResetLocked();
        }
    }

    /// <summary>Adds one echo pair. Returns false (and ignores it) when the server frequency is unknown or the times are inconsistent.</summary>
    /// <param name="localSend">Local ticks when the request was sent (echoed back by the server).</param>
    /// <param name="serverTicks">The server's clock when it answered.</param>
    /// <param name="localReceive">Local ticks when the response arrived.</param>
    public bool AddSample(long localSend, long serverTicks, long localReceive)
    {
        lock (_lock)
        {
            if (_serverFrequency <= 0 || localReceive < localSend || serverTicks <= 0)
            {
                return false;
            }
            var rtt = (double)(localReceive - localSend) / _localFrequency;
            if (rtt > 1.0)
            {
                return false;
            }
            var localMid = (localSend + (localReceive - localSend) / 2.0) / _localFrequency;
            var offset = (double)serverTicks / _serverFrequency - localMid;
            _rttSeconds[_next] = rtt;
            _offsetSeconds[_next] = offset;
            _next = (_next + 1) % _rttSeconds.Length;
            if (_filled < _rttSeconds.Length)
            {
                _filled++;
            }
            var best = 0;
            for (var i = 1; i < _filled; i++)
            {
                if (_rttSeconds[i] < _rttSeconds[best])
                {
                    best = i;
                }
            }
            _bestRtt = _rttSeconds[best];
            _bestOffset = _offsetSeconds[best];
            return true;
        }
    }

    /// <summary>Converts a server clock reading to local ticks; false when not synchronised or the stamp is 0.</summary>
    public bool TryServerToLocal(ulong serverTicks, out long localTicks)
    {
        lock (_lock)
        {
            if (_filled == 0 || serverTicks == 0)
            {
                localTicks = 0;
                return false;
            }
            var localSeconds = (double)serverTicks / _serverFrequency - _bestOffset;
            localTicks = (long)(localSeconds * _localFrequency);
            return true;
        }
    }

    private void ResetLocked()
    {
        _next = 0;
        _filled = 0;
        _bestOffset = 0;
        _bestRtt = double.NaN;
    }
}
