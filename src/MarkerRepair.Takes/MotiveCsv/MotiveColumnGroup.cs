namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// One asset of a Motive CSV file: consecutive columns sharing Type, Name and ID. Holds the column
/// index (0-based, in the file's rows) of each component slot, or -1 where the file has none.
/// </summary>
internal sealed class MotiveColumnGroup
{
    private readonly int[] _columns = [-1, -1, -1, -1, -1, -1, -1, -1, -1];

    /// <summary>Creates an empty group starting at <paramref name="firstColumn"/>.</summary>
    public MotiveColumnGroup(MotiveColumnType type, string name, string id, int firstColumn)
    {
        Type = type;
        Name = name;
        Id = id;
        FirstColumn = firstColumn;
        LastColumn = firstColumn;
    }

    /// <summary>The asset type.</summary>
    public MotiveColumnType Type { get; }

    /// <summary>The Name row text, verbatim.</summary>
    public string Name { get; }

    /// <summary>The ID row text, verbatim.</summary>
    public string Id { get; }

    /// <summary>The Parent row text (first non-empty cell of the group), or empty.</summary>
    public string Parent { get; set; } = string.Empty;

    /// <summary>First column index.</summary>
    public int FirstColumn { get; }

    /// <summary>Last column index.</summary>
    public int LastColumn { get; set; }

    /// <summary>Markers attached to this body (rigid bodies and bones only), in column order.</summary>
    public List<MotiveColumnGroup> Attached { get; } = [];

    /// <summary>The column of a slot, or -1.</summary>
    public int this[MotiveComponentSlot slot] => _columns[(int)slot];

    /// <summary>True when the slot already has a column.</summary>
    public bool Has(MotiveComponentSlot slot) => slot != MotiveComponentSlot.Other && _columns[(int)slot] >= 0;

    /// <summary>Assigns a column to a slot (ignored for <see cref="MotiveComponentSlot.Other"/>).</summary>
    public void Set(MotiveComponentSlot slot, int column)
    {
        if (slot != MotiveComponentSlot.Other)
        {
            _columns[(int)slot] = column;
        }
    }

    /// <summary>True for rigid bodies and bones.</summary>
    public bool IsBody => Type is MotiveColumnType.RigidBody or MotiveColumnType.Bone;

    /// <summary>True for rigid body markers and bone markers.</summary>
    public bool IsAttachedMarker => Type is MotiveColumnType.RigidBodyMarker or MotiveColumnType.BoneMarker;
}
