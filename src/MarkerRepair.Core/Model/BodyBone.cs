namespace MarkerRepair.Core.Model;

/// <summary>A bone: the fixed distance between two joints of the same segment (derived from the joints).</summary>
/// <param name="Segment">The segment carrying both joints.</param>
/// <param name="FromJoint">Proximal joint name (toward the root).</param>
/// <param name="ToJoint">Distal joint name.</param>
/// <param name="LengthMetres">Distance between the two centres in the segment's frame, metres.</param>
public sealed record BodyBone(string Segment, string FromJoint, string ToJoint, double LengthMetres);
