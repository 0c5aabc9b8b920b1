using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>A camera description: name, position (stream units, Motive axes) and orientation (X, Y, Z, W).</summary>
/// <param name="Name">Camera name.</param>
/// <param name="Position">Camera position.</param>
/// <param name="Orientation">Camera orientation.</param>
public sealed record CameraDescription(string Name, Vector3 Position, Quaternion Orientation) : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.Camera;
}
