using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A labeled marker (also used for 4.1+ asset markers). The id packs the model (asset) id and the marker
/// id: <c>model &lt;&lt; 16 | marker</c>; model 0 is an unlabeled or point-cloud marker.
/// </summary>
/// <param name="Id">Packed id (<see cref="ModelId"/> &lt;&lt; 16 | <see cref="MarkerId"/>).</param>
/// <param name="Position">Position in the stream's units (Motive default: metres), Motive axes (Y-up, right-handed).</param>
/// <param name="Size">Marker diameter, same units.</param>
/// <param name="Params">Params bits (2.6+): occluded, solved, has model, unlabeled, active.</param>
/// <param name="Residual">Residual (3.0+), same units as the position (Motive sends metres).</param>
public readonly record struct LabeledMarker(int Id, Vector3 Position, float Size, LabeledMarkerParams Params, float Residual)
{
    /// <summary>The model (asset) id: the high 16 bits of <see cref="Id"/>.</summary>
    public int ModelId => (int)((uint)Id >> 16);

    /// <summary>The marker id within its model: the low 16 bits of <see cref="Id"/>.</summary>
    public int MarkerId => Id & 0xFFFF;

    /// <summary>True when the occluded bit is set.</summary>
    public bool Occluded => (Params & LabeledMarkerParams.Occluded) != 0;

    /// <summary>Packs a model id and a marker id (each 0 to 65535).</summary>
    public static int MakeId(int modelId, int markerId) => (int)(((uint)modelId << 16) | ((uint)markerId & 0xFFFF));
}
