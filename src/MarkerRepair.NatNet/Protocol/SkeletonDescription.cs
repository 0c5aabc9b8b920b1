namespace MarkerRepair.NatNet.Protocol;

/// <summary>A skeleton description (2.1+): name, id and its bones (rigid-body descriptions with parent ids).</summary>
/// <param name="Name">Skeleton name.</param>
/// <param name="Id">Skeleton id.</param>
/// <param name="Bones">Bones, in frame order.</param>
public sealed record SkeletonDescription(string Name, int Id, IReadOnlyList<RigidBodyDescription> Bones) : DataDescription
{
    /// <inheritdoc />
    public override DataDescriptionType Type => DataDescriptionType.Skeleton;
}
