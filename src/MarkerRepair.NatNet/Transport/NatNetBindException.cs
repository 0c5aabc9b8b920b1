using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.NatNet.Transport;

/// <summary>
/// A NatNet client or server could not open one of its sockets: the port is taken, the address is
/// not local, or a multicast group could not be joined. This is a configuration error, not a
/// transient one: hosts (the <c>markerrepair</c> CLI) report <see cref="Exception.Message"/> and
/// exit with code 2.
/// </summary>
public sealed class NatNetBindException : Exception
{
    /// <summary>Creates the exception.</summary>
    public NatNetBindException(string message, IPEndPoint endPoint, NatNetBindFailure failure, Exception? inner)
        : base(message, inner)
    {
        EndPoint = endPoint;
        Failure = failure;
    }

    /// <summary>Creates the exception (serialisation-style constructor for analyzers; prefer the full one).</summary>
    public NatNetBindException()
        : this("NatNet socket could not be opened", new IPEndPoint(IPAddress.Any, 0), NatNetBindFailure.Other, null)
    {
    }

    /// <summary>Creates the exception with a message.</summary>
    public NatNetBindException(string message)
        : this(message, new IPEndPoint(IPAddress.Any, 0), NatNetBindFailure.Other, null)
    {
    }

    /// <summary>Creates the exception with a message and cause.</summary>
    public NatNetBindException(string message, Exception innerException)
        : this(message, new IPEndPoint(IPAddress.Any, 0), NatNetBindFailure.Other, innerException)
    {
    }

    /// <summary>The local address and port that could not be used.</summary>
    public IPEndPoint EndPoint { get; }

    /// <summary>The kind of failure.</summary>
    public NatNetBindFailure Failure { get; }

    /// <summary>The socket error code, when the cause was a <see cref="SocketException"/>.</summary>
    public SocketError? SocketError => (InnerException as SocketException)?.SocketErrorCode;
}
