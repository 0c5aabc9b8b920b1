namespace MarkerRepair.NatNet.Transport;

/// <summary>Receives log messages from a NatNet client, server or relay. Called on their threads
/// (receive, timer): keep it quick and never throw. Not called per frame in steady state.</summary>
/// <param name="level">Severity.</param>
/// <param name="message">The message (English, invariant culture).</param>
public delegate void NatNetLogHandler(NatNetLogLevel level, string message);
