namespace MarkerRepair.Takes;

/// <summary>The take file formats MarkerRepair reads and writes.</summary>
public enum TakeFormat
{
    /// <summary>Motive's CSV export (Format Version 1.23).</summary>
    MotiveCsv,

    /// <summary>C3D (Motive, Vicon, Qualisys exports).</summary>
    C3d,

    /// <summary>TRC (OpenSim's marker format).</summary>
    Trc,
}
