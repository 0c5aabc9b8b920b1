namespace MarkerRepair.NatNet.Transport;

/// <summary>Severity of a <see cref="NatNetLogHandler"/> message.</summary>
public enum NatNetLogLevel
{
    /// <summary>Detail for troubleshooting.</summary>
    Debug = 0,

    /// <summary>A normal event: a client connected, the upstream came back.</summary>
    Information = 1,

    /// <summary>Something went wrong but the loop carries on: a frame too large, a client dropped, upstream lost.</summary>
    Warning = 2,

    /// <summary>A component stopped working (e.g. the recording file failed).</summary>
    Error = 3,
}
