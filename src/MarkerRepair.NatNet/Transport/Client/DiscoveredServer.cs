using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>A server that answered a discovery request.</summary>
/// <param name="EndPoint">The address and port its SERVERINFO came from (its command endpoint).</param>
/// <param name="Info">Its SERVERINFO (application, versions, data port, multicast group).</param>
public sealed record DiscoveredServer(IPEndPoint EndPoint, ServerInfoMessage Info);
