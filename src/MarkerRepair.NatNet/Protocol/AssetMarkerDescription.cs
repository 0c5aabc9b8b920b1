using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>A marker of a 4.1+ asset description.</summary>
/// <param name="Name">Marker name.</param>
/// <param name="Id">Marker id.</param>
/// <param name="Position">Initial position, stream units (Motive default: metres).</param>
/// <param name="Size">Marker diameter, same units.</param>
/// <param name="Params">Marker params bits.</param>
public readonly record struct AssetMarkerDescription(string Name, int Id, Vector3 Position, float Size, short Params);
