using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>
/// Forwards a request that would change Motive (recording, timeline control) to the upstream server
/// and returns its answer, or null when the upstream did not answer or answered
/// NAT_UNRECOGNIZED_REQUEST. Called on a thread-pool thread, never on the server's receive thread.
/// </summary>
/// <param name="command">The request text exactly as the client sent it (e.g. "StartRecording").</param>
/// <param name="cancellationToken">Cancelled when the server stops.</param>
public delegate Task<ResponseMessage?> NatNetRequestForwarder(string command, CancellationToken cancellationToken);
