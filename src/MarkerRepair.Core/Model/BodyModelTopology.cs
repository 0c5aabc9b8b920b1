namespace MarkerRepair.Core.Model;

/// <summary>What <see cref="BodyModelValidator"/> derives from a valid definition.</summary>
internal sealed record BodyModelTopology(int[] ParentSegment, int[] ParentJoint, int[] Order, IReadOnlyList<BodyBone> Bones);
