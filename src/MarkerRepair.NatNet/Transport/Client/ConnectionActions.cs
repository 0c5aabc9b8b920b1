namespace MarkerRepair.NatNet.Transport.Client;

/// <summary>What <see cref="ConnectionMonitor"/> asks the client to do after an input.</summary>
[Flags]
internal enum ConnectionActions
{
    None = 0,
    SendConnect = 1 << 0,
    SendKeepAlive = 1 << 1,
    SendEcho = 1 << 2,
    RequestModelDefinitions = 1 << 3,
    ReportConnected = 1 << 4,
    ReportLost = 1 << 5,
}
