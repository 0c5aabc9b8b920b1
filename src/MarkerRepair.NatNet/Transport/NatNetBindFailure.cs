namespace MarkerRepair.NatNet.Transport;

/// <summary>Why a NatNet socket could not be opened (see <see cref="NatNetBindException"/>).</summary>
public enum NatNetBindFailure
{
    /// <summary>Some other socket error (the inner exception says which).</summary>
    Other = 0,

    /// <summary>The port is already taken by another socket on that address.</summary>
    PortInUse = 1,

    /// <summary>The address is not one of this machine's addresses.</summary>
    AddressNotLocal = 2,

    /// <summary>The operating system refused (a privileged port, or a firewall policy).</summary>
    AccessDenied = 3,

    /// <summary>The multicast group could not be joined on the chosen interface.</summary>
    MulticastJoinFailed = 4,
}
