namespace MarkerRepair.Takes.C3d;

/// <summary>A parameter group record (negative group id in the file).</summary>
/// <param name="Id">Group number, 1..127.</param>
/// <param name="Name">Group name, e.g. POINT.</param>
/// <param name="Description">Description text.</param>
/// <param name="Locked">True when the file marked the group locked (negative name length).</param>
internal sealed record C3dGroup(int Id, string Name, string Description, bool Locked);
