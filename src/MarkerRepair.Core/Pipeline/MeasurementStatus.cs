namespace MarkerRepair.Core.Pipeline;

/// <summary>The detect stage's verdict on a marker's measurement in the current frame.</summary>
public enum MeasurementStatus : byte
{
    /// <summary>No measurement this frame (absent, NaN or occluded).</summary>
    Missing,

    /// <summary>Measured and accepted (or used to start the filter).</summary>
    Accepted,

    /// <summary>Given by an identify stage from an anonymous marker, and accepted.</summary>
    Relabelled,

    /// <summary>Measured under the other label of a swapped pair, exchanged back, and accepted.</summary>
    Swapped,

    /// <summary>Measured but rejected (jump, or a later stage's mis-track test); replaced by an estimate.</summary>
    Rejected,
}
