using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>The outcome of a request: its status and, when answered, the response.</summary>
/// <param name="Status">How the request ended.</param>
/// <param name="Response">The NAT_RESPONSE when <see cref="NatNetRequestStatus.Answered"/>; otherwise null.</param>
public readonly record struct NatNetRequestResult(NatNetRequestStatus Status, ResponseMessage? Response);
