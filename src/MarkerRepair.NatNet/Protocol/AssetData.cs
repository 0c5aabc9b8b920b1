namespace MarkerRepair.NatNet.Protocol;

/// <summary>A 4.1+ asset in a frame: id and ranges into <see cref="FrameOfData.AssetRigidBodies"/> and <see cref="FrameOfData.AssetMarkers"/>.</summary>
/// <param name="Id">Asset id.</param>
/// <param name="FirstRigidBody">Index of its first rigid body.</param>
/// <param name="RigidBodyCount">Number of rigid bodies.</param>
/// <param name="FirstMarker">Index of its first marker.</param>
/// <param name="MarkerCount">Number of markers.</param>
public readonly record struct AssetData(int Id, int FirstRigidBody, int RigidBodyCount, int FirstMarker, int MarkerCount);
