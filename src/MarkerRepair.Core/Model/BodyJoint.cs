using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Model;

/// <summary>A joint (centre of rotation) between a parent segment and a child segment.</summary>
/// <param name="Parent">Parent segment name.</param>
/// <param name="Child">Child segment name.</param>
/// <param name="CentreInParentMetres">The centre in the parent's local frame, metres.</param>
/// <param name="CentreInChildMetres">The centre in the child's local frame, metres.</param>
/// <param name="ResidualMetres">RMS disagreement of the two placements during calibration (SCoRE residual), metres; NaN when unknown.</param>
public sealed record BodyJoint(string Parent, string Child, Vec3 CentreInParentMetres, Vec3 CentreInChildMetres, double ResidualMetres)
{
    /// <summary>The joint's name, <c>Parent-Child</c>.</summary>
    public string Name => Parent + "-" + Child;
}
