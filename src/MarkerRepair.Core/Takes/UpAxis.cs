namespace MarkerRepair.Core.Takes;

/// <summary>Which axis of a take points up. NatNet and Motive's default is Y-up, right-handed;
/// C3D exports are often Z-up. MarkerRepair never changes axes silently.</summary>
public enum UpAxis
{
    /// <summary>Not stated by the file.</summary>
    Unknown,

    /// <summary>Y up (Motive, NatNet, TRC from OpenSim).</summary>
    Y,

    /// <summary>Z up (many C3D files).</summary>
    Z,
}
