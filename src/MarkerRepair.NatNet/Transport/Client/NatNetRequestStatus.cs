namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>How a request sent with <see cref="NatNetClient.SendRequestAsync"/> ended.</summary>
public enum NatNetRequestStatus
{
    /// <summary>The server answered with NAT_RESPONSE.</summary>
    Answered = 0,

    /// <summary>The server answered NAT_UNRECOGNIZED_REQUEST.</summary>
    Unrecognized = 1,

    /// <summary>No answer within the timeout, after every try.</summary>
    TimedOut = 2,

    /// <summary>The client is not started or was disposed.</summary>
    NotConnected = 3,
}
