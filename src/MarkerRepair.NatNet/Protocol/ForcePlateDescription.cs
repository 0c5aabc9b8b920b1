using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>A force-plate description (2.9+).</summary>
/// <param name="Id">Force plate id.</param>
/// <param name="SerialNumber">Serial number.</param>
/// <param name="Width">Plate width (plate units, usually inches or metres as configured in Motive).</param>
/// <param name="Length">Plate length, same units.</param>
/// <param name="Origin">Electrical centre offset, same units.</param>
/// <param name="CalibrationMatrix">12 x 12 calibration matrix, row-major (144 values).</param>
/// <param name="Corners">The 4 corners in world coordinates (stream units).</param>
/// <param name="PlateType">Plate type code.</param>
/// <param name="ChannelDataType">Channel data type code.</param>
/// <param name="ChannelNames">Channel names, in frame order.</param>
public sealed record ForcePlateDescription(
    int Id,
    string SerialNumber,
    float Width,
    float Length,
    Vector3 Origin,
    IReadOnlyList<float> CalibrationMatrix,
    IReadOnlyList<Vector3> Corners,
    int PlateType,
    int ChannelDataType,
    IReadOnlyList<string> ChannelNames) : DataDescription
{
    /// <summary>Values in the calibration matrix (12 x 12).</summary>
    public const int CalibrationValues = 144;

    /// <summary>Number of corners.</summary>
    public const int CornerCount = 4;

    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.ForcePlate;
}
