namespace NatNetML;

/// <summary>A camera definition: name, position (metres) and orientation (qx, qy, qz, qw), Motive axes.</summary>
public sealed class Camera : DataDescriptor
{
    /// <summary>Creates an empty definition.</summary>
    public Camera() => type = (int)DataDescriptorType.eCameraData;

    /// <summary>Name.</summary>
    public string Name { get; set; } = string.Empty;

    /// <summary>X, metres.</summary>
    public float x { get; set; }

    /// <summary>Y (up), metres.</summary>
    public float y { get; set; }

    /// <summary>Z, metres.</summary>
    public float z { get; set; }

    /// <summary>Quaternion X.</summary>
    public float qx { get; set; }

    /// <summary>Quaternion Y.</summary>
    public float qy { get; set; }

    /// <summary>Quaternion Z.</summary>
    public float qz { get; set; }

    /// <summary>Quaternion W.</summary>
    public float qw { get; set; }
}
