namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>What one column of an asset holds: the component row ("Rotation", "Position",
/// "Mean Marker Error", "Marker Quality") with the axis row ("X", "Y", "Z", "W").</summary>
internal enum MotiveComponentSlot
{
    /// <summary>Rotation X (quaternion).</summary>
    RotationX,

    /// <summary>Rotation Y.</summary>
    RotationY,

    /// <summary>Rotation Z.</summary>
    RotationZ,

    /// <summary>Rotation W (scalar part).</summary>
    RotationW,

    /// <summary>Position X.</summary>
    PositionX,

    /// <summary>Position Y.</summary>
    PositionY,

    /// <summary>Position Z.</summary>
    PositionZ,

    /// <summary>Mean Marker Error (a length).</summary>
    MeanMarkerError,

    /// <summary>Marker Quality (0..1).</summary>
    MarkerQuality,

    /// <summary>A component this reader does not model (the column is skipped).</summary>
    Other,
}
