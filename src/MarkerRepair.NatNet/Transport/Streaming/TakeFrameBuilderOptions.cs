namespace MarkerRepair.NatNet.Transport.Streaming;

/// <summary>How a take becomes NatNet model definitions and frames (see <see cref="TakeFrameBuilder"/>).</summary>
public sealed record TakeFrameBuilderOptions
{
    /// <summary>Rotate a Z-up take to NatNet's Y-up ((x, y, z) becomes (x, z, -y)). Y-up and unknown takes are sent as they are.</summary>
    public bool ConvertZUpToYUp { get; init; } = true;

    /// <summary>Marker diameter sent for every labeled marker, metres.</summary>
    public float MarkerSizeMetres { get; init; } = 0.014f;

    /// <summary>Name of the marker set for labels without an "Asset:" prefix.</summary>
    public string UnprefixedMarkerSetName { get; init; } = "Markers";

    /// <summary>Also send Motive's "all" marker set (every marker, full names).</summary>
    public bool IncludeAllMarkerSet { get; init; } = true;

    /// <summary>Send the take's rigid bodies (bones are not sent).</summary>
    public bool IncludeRigidBodies { get; init; } = true;
}
