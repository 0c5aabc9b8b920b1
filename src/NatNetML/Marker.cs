namespace NatNetML;

/// <summary>A marker in a frame: position in metres (Motive default units), Motive axes (Y-up, right-handed).</summary>
public sealed class Marker
{
    /// <summary>Labeled markers: <c>model &lt;&lt; 16 | marker</c> (model 0: unlabeled); marker-set and other markers: the index, or 0.</summary>
    public int ID { get; set; }

    /// <summary>X, metres.</summary>
    public float x { get; set; }

    /// <summary>Y (up), metres.</summary>
    public float y { get; set; }

    /// <summary>Z, metres.</summary>
    public float z { get; set; }

    /// <summary>Diameter, metres (labeled markers).</summary>
    public float size { get; set; }

    /// <summary>Residual, metres (labeled markers, NatNet 3.0+).</summary>
    public float residual { get; set; }

    /// <summary>Params bits (labeled markers): 0x01 occluded, 0x02 point-cloud solved, 0x04 model solved,
    /// 0x08 has model, 0x10 unlabeled, 0x20 active.</summary>
    public short parameters { get; set; }

    internal void CopyFrom(Marker other)
    {
        ID = other.ID;
        x = other.x;
        y = other.y;
        z = other.z;
        size = other.size;
        residual = other.residual;
        parameters = other.parameters;
    }
}
