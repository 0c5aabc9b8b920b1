namespace MarkerRepair.NatNet.Protocol;

/// <summary>NatNet message identifiers (the first uint16 of every packet, little-endian).</summary>
public enum NatNetMessageId : ushort
{
    /// <summary>NAT_CONNECT: client to server, sender name and versions (4.x: bitstream request).</summary>
    Connect = 0,

    /// <summary>NAT_SERVERINFO: server to client, answer to CONNECT or DISCOVERY.</summary>
    ServerInfo = 1,

    /// <summary>NAT_REQUEST: a command string such as "FrameRate".</summary>
    Request = 2,

    /// <summary>NAT_RESPONSE: a string or a 4-byte value.</summary>
    Response = 3,

    /// <summary>NAT_REQUEST_MODELDEF: empty payload.</summary>
    RequestModelDef = 4,

    /// <summary>NAT_MODELDEF: the data descriptions.</summary>
    ModelDef = 5,

    /// <summary>NAT_REQUEST_FRAMEOFDATA: empty payload.</summary>
    RequestFrameOfData = 6,

    /// <summary>NAT_FRAMEOFDATA: one mocap frame.</summary>
    FrameOfData = 7,

    /// <summary>NAT_MESSAGESTRING: a text message.</summary>
    MessageString = 8,

    /// <summary>NAT_DISCONNECT: empty payload.</summary>
    Disconnect = 9,

    /// <summary>NAT_KEEPALIVE: empty payload.</summary>
    KeepAlive = 10,

    /// <summary>NAT_DISCONNECTBYTIMEOUT: empty payload.</summary>
    DisconnectByTimeout = 11,

    /// <summary>NAT_ECHOREQUEST: one int64 client timestamp.</summary>
    EchoRequest = 12,

    /// <summary>NAT_ECHORESPONSE: the echoed client timestamp and the server's receive timestamp.</summary>
    EchoResponse = 13,

    /// <summary>NAT_DISCOVERY: broadcast by clients looking for servers (sender layout).</summary>
    Discovery = 14,

    /// <summary>NAT_UNRECOGNIZED_REQUEST: reply to an unknown NAT_REQUEST.</summary>
    UnrecognizedRequest = 100,
}
