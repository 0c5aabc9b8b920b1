using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>
/// A host's own answer to a NAT_REQUEST, tried before the built-in answers (e.g. <c>serve</c> handling
/// "TimelinePlay"). Return null to let the server answer (built-in, forwarded or UNRECOGNIZED).
/// Called on the server's command receive thread: return quickly, never throw.
/// </summary>
/// <param name="command">The request text.</param>
/// <param name="client">Where it came from.</param>
public delegate ResponseMessage? NatNetRequestHandler(string command, IPEndPoint client);
