namespace NatNetML;

/// <summary>A force plate definition.</summary>
public sealed class ForcePlate : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public ForcePlate() => type = (int)DataDescriptorType.eForcePlateData;

    /// <summary>Id.</summary>
    public int ID { get; set; }

    /// <summary>Serial number.</summary>
    public string Serial { get; set; } = string.Empty;

    /// <summary>Width (plate units).</summary>
    public float Width { get; set; }

    /// <summary>Length (plate units).</summary>
    public float Length { get; set; }

    /// <summary>Electrical centre offset X.</summary>
    public float OriginX { get; set; }

    /// <summary>Electrical centre offset Y.</summary>
    public float OriginY { get; set; }

    /// <summary>Electrical centre offset Z.</summary>
    public float OriginZ { get; set; }

    /// <summary>12 x 12 calibration matrix.</summary>
    public float[,] CalibrationMatrix { get; set; } = new float[12, 12];

    /// <summary>4 corners x 3 coordinates, world (metres).</summary>
    public float[,] Corners { get; set; } = new float[4, 3];

    /// <summary>Plate type code.</summary>
    public int PlateType { get; set; }

    /// <summary>Channel data type code.</summary>
    public int ChannelDataType { get; set; }

    /// <summary>Number of channels.</summary>
    public int ChannelCount { get; set; }

    /// <summary>Channel names.</summary>
    public string[] ChannelNames { get; set; } = [];
}
