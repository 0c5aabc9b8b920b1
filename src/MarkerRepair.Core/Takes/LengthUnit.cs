namespace MarkerRepair.Core.Takes;

/// <summary>A length unit as a file states it. MarkerRepair holds every position in metres.</summary>
public enum LengthUnit
{
    /// <summary>Metres (NatNet's unit).</summary>
    Metres,

    /// <summary>Millimetres (usual in C3D and Motive CSV).</summary>
    Millimetres,

    /// <summary>Centimetres.</summary>
    Centimetres,
}
