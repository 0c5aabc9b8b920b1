using System.Net;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>A unicast client of a <see cref="NatNetServer"/>, as seen at one moment.</summary>
/// <param name="EndPoint">The address and port its CONNECT or KEEPALIVE came from (frames go there).</param>
/// <param name="Version">The bitstream version it is sent.</param>
/// <param name="LastHeardTimestamp">When it was last heard, in ticks of the server's <see cref="TimeProvider"/>.</param>
public sealed record NatNetClientEntry(IPEndPoint EndPoint, NatNetVersion Version, long LastHeardTimestamp);
