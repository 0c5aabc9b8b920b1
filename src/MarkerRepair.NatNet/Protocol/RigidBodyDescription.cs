using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A rigid-body (or skeleton bone, or asset rigid body) description. Wire layout by version: 2.0+ name, id,
/// parent id, offset; 3.0+ markers (offsets and active labels); 4.0+ marker names; 4.2+ a rotation offset
/// after the position offset. Units: stream units (Motive default: metres), Motive axes (Y-up, right-handed).
/// </summary>
/// <param name="Name">Rigid body or bone name.</param>
/// <param name="Id">Id (bones: the bone id).</param>
/// <param name="ParentId">Parent id (-1 when none).</param>
/// <param name="Offset">Position offset from the parent.</param>
/// <param name="Markers">The body's markers (3.0+; empty before).</param>
public sealed record RigidBodyDescription(string Name, int Id, int ParentId, Vector3 Offset, IReadOnlyList<RigidBodyMarkerDescription> Markers)
    : DataDescription
{
    /// <summary>4.2+: rotation offset from the parent (X, Y, Z, W); identity before 4.2.</summary>
    public Quaternion RotationOffset { get; init; } = Quaternion.Identity;

    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.RigidBody;
}
