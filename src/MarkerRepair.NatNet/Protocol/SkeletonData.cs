namespace MarkerRepair.NatNet.Protocol;

/// <summary>A skeleton in a frame: its id and the range of its bones in <see cref="FrameOfData.SkeletonBones"/>.</summary>
/// <param name="Id">Skeleton id.</param>
/// <param name="FirstBone">Index of its first bone in <see cref="FrameOfData.SkeletonBones"/>.</param>
/// <param name="BoneCount">Number of bones.</param>
public readonly record struct SkeletonData(int Id, int FirstBone, int BoneCount);
