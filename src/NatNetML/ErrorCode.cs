namespace NatNetML;

/// <summary>The integer results of <see cref="NatNetClientML"/> methods (0 is success).</summary>
public enum ErrorCode
{
    /// <summary>Success.</summary>
    OK = 0,

    /// <summary>An internal failure.</summary>
    Internal = 1,

    /// <summary>The server answered with an error (e.g. NAT_UNRECOGNIZED_REQUEST).</summary>
    External = 2,

    /// <summary>No answer from the server, or a socket could not be opened.</summary>
    Network = 3,

    /// <summary>Anything else.</summary>
    Other = 4,

    /// <summary>An argument is invalid (an address that does not parse).</summary>
    InvalidArgument = 5,

    /// <summary>Not possible now (not connected).</summary>
    InvalidOperation = 6,
}
