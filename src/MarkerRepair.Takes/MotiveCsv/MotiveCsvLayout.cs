using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>
/// Which file column feeds which part of a take: markers, rigid bodies and bones with their
/// attached markers. Built once from the header; the data rows then only index arrays.
/// Attached markers ("Rigid Body Marker", "Bone Marker") find their body by, in order: the Parent
/// row naming a body; a name prefix ("RB1:Marker1" belongs to "RB1"); the nearest body of the
/// matching kind to their left (Motive lists each body's markers after it).
/// </summary>
internal sealed class MotiveCsvLayout
{
    private readonly MotiveCsvHeader _header;
    private readonly List<MotiveColumnGroup> _pendingAttached = [];

    private MotiveCsvLayout(MotiveCsvHeader header)
    {
        _header = header;
        Parsed = new bool[header.Width];
    }

    /// <summary>Marker groups in column order.</summary>
    public List<MotiveColumnGroup> Markers { get; } = [];

    /// <summary>Rigid bodies and bones in column order, each with its attached markers.</summary>
    public List<MotiveColumnGroup> Bodies { get; } = [];

    /// <summary>Columns whose cells are parsed (Frame and Time are handled apart).</summary>
    public bool[] Parsed { get; }

    /// <summary>Number of columns.</summary>
    public int Width => _header.Width;

    /// <summary>Builds the layout.</summary>
    /// <exception cref="TakeFormatException">An asset lacks a component, or rotations are Euler angles.</exception>
    public static MotiveCsvLayout Build(MotiveCsvHeader header, string path)
    {
        var layout = new MotiveCsvLayout(header);
        layout.Group(path);
        layout.Attach(path);
        return layout;
    }

    /// <summary>A readable description of a column for error messages, e.g. "Marker 'LASI' Position Y".</summary>
    public string Describe(int column)
    {
        if (column == 0)
        {
            return MotiveCsvLabels.Frame;
        }
        if (column == 1)
        {
            return MotiveCsvLabels.TimeSeconds;
        }
        var type = _header.Type?.Cell(column).Trim() ?? string.Empty;
        var name = _header.Name?.Cell(column) ?? string.Empty;
        var component = _header.Component?.Cell(column).Trim() ?? string.Empty;
        var axis = _header.Axis.Cell(column).Trim();
        return $"{type} '{name}' {component} {axis}".Trim();
    }

    private void Group(string path)
    {
        var header = _header;
        var componentLine = header.Component?.Line ?? header.Axis.Line;
        MotiveColumnGroup? current = null;
        for (var c = 2; c < header.Width; c++)
        {
            var type = MotiveCsvLabels.ParseType(header.Type!.Cell(c));
            if (type == MotiveColumnType.Unknown)
            {
                // An asset type this reader does not model: skipped, not an error.
                if (current is not null)
                {
                    Finish(current, path, componentLine);
                    current = null;
                }
                continue;
            }
            var name = header.Name!.Cell(c);
            var id = header.Id?.Cell(c) ?? string.Empty;
            var slot = MotiveCsvLabels.ParseSlot(header.Component!.Cell(c), header.Axis.Cell(c));
            if (current is null || current.Type != type || !string.Equals(current.Name, name, StringComparison.Ordinal)
                || !string.Equals(current.Id, id, StringComparison.Ordinal) || current.Has(slot))
            {
                if (current is not null)
                {
                    Finish(current, path, componentLine);
                }
                current = new MotiveColumnGroup(type, name, id, c);
                if (type == MotiveColumnType.Marker)
                {
                    Markers.Add(current);
                }
                else if (current.IsBody)
                {
                    Bodies.Add(current);
                }
                else
                {
                    _pendingAttached.Add(current);
                }
            }
            current.LastColumn = c;
            if (current.Parent.Length == 0)
            {
                current.Parent = (header.Parent?.Cell(c) ?? string.Empty).Trim();
            }
            if (Accepts(type, slot))
            {
                current.Set(slot, c);
                Parsed[c] = true;
            }
        }
        if (current is not null)
        {
            Finish(current, path, componentLine);
        }
    }

    private static bool Accepts(MotiveColumnType type, MotiveComponentSlot slot) => type switch
    {
        MotiveColumnType.Marker => slot is >= MotiveComponentSlot.PositionX and <= MotiveComponentSlot.PositionZ,
        MotiveColumnType.RigidBody or MotiveColumnType.Bone => slot <= MotiveComponentSlot.MeanMarkerError,
        MotiveColumnType.RigidBodyMarker or MotiveColumnType.BoneMarker =>
            slot is (>= MotiveComponentSlot.PositionX and <= MotiveComponentSlot.PositionZ) or MotiveComponentSlot.MarkerQuality,
        _ => false,
    };

    private void Finish(MotiveColumnGroup group, string path, int componentLine)
    {
        var what = $"{MotiveCsvLabels.TypeText(group.Type)} '{group.Name}'";
        var hasPosition = group.Has(MotiveComponentSlot.PositionX) || group.Has(MotiveComponentSlot.PositionY) || group.Has(MotiveComponentSlot.PositionZ);
        var fullPosition = group.Has(MotiveComponentSlot.PositionX) && group.Has(MotiveComponentSlot.PositionY) && group.Has(MotiveComponentSlot.PositionZ);
        if (!group.IsBody)
        {
            if (!fullPosition)
            {
                throw new TakeFormatException(path, MotiveCsvHeader.Location(componentLine, group.FirstColumn),
                    $"{what} needs Position X, Y and Z columns");
            }
            return;
        }
        if (hasPosition && !fullPosition)
        {
            throw new TakeFormatException(path, MotiveCsvHeader.Location(componentLine, group.FirstColumn),
                $"{what} has an incomplete Position (needs X, Y and Z)");
        }
        var rx = group.Has(MotiveComponentSlot.RotationX);
        var ry = group.Has(MotiveComponentSlot.RotationY);
        var rz = group.Has(MotiveComponentSlot.RotationZ);
        var rw = group.Has(MotiveComponentSlot.RotationW);
        if (!(rx || ry || rz || rw))
        {
            return;
        }
        var rotationType = (_header.Get(MotiveCsvLabels.RotationType) ?? MotiveCsvLabels.Quaternion).Trim();
        if (!rw || !rotationType.Equals(MotiveCsvLabels.Quaternion, StringComparison.OrdinalIgnoreCase))
        {
            if (!rotationType.Equals(MotiveCsvLabels.Quaternion, StringComparison.OrdinalIgnoreCase))
            {
                throw new TakeFormatException(path, MotiveCsvHeader.Location(componentLine, group.FirstColumn),
                    $"{what} has Euler-angle rotations (Rotation Type '{rotationType}'), which MarkerRepair does not read; export the take again from Motive with Rotation Type Quaternion");
            }
            throw new TakeFormatException(path, MotiveCsvHeader.Location(componentLine, group.FirstColumn),
                $"{what} has an incomplete quaternion Rotation (needs X, Y, Z and W)");
        }
        if (!(rx && ry && rz))
        {
            throw new TakeFormatException(path, MotiveCsvHeader.Location(componentLine, group.FirstColumn),
                $"{what} has an incomplete quaternion Rotation (needs X, Y, Z and W)");
        }
    }

    private void Attach(string path)
    {
        foreach (var marker in _pendingAttached)
        {
            var owner = FindByName(marker.Parent, marker.Type) ?? FindByPrefix(marker) ?? FindPreceding(marker);
            if (owner is null)
            {
                var line = _header.Type!.Line;
                throw new TakeFormatException(path, MotiveCsvHeader.Location(line, marker.FirstColumn),
                    $"{MotiveCsvLabels.TypeText(marker.Type)} '{marker.Name}' belongs to no {(marker.Type == MotiveColumnType.BoneMarker ? "bone" : "rigid body")} in the file");
            }
            owner.Attached.Add(marker);
        }
    }

    private static MotiveColumnType BodyTypeOf(MotiveColumnType attachedType) =>
        attachedType == MotiveColumnType.BoneMarker ? MotiveColumnType.Bone : MotiveColumnType.RigidBody;

    private MotiveColumnGroup? FindByName(string name, MotiveColumnType attachedType)
    {
        if (name.Length == 0)
        {
            return null;
        }
        MotiveColumnGroup? any = null;
        foreach (var body in Bodies)
        {
            if (string.Equals(body.Name, name, StringComparison.Ordinal))
            {
                if (body.Type == BodyTypeOf(attachedType))
                {
                    return body;
                }
                any ??= body;
            }
        }
        return any;
    }

    private MotiveColumnGroup? FindByPrefix(MotiveColumnGroup marker)
    {
        MotiveColumnGroup? best = null;
        foreach (var body in Bodies)
        {
            if (body.Type != BodyTypeOf(marker.Type) || body.Name.Length == 0 || marker.Name.Length <= body.Name.Length
                || marker.Name[body.Name.Length] != ':' || !marker.Name.StartsWith(body.Name, StringComparison.Ordinal))
            {
                continue;
            }
            if (best is null || body.Name.Length > best.Name.Length)
            {
                best = body;
            }
        }
        return best;
    }

    private MotiveColumnGroup? FindPreceding(MotiveColumnGroup marker)
    {
        MotiveColumnGroup? best = null;
        foreach (var body in Bodies)
        {
            if (body.Type == BodyTypeOf(marker.Type) && body.FirstColumn < marker.FirstColumn)
            {
                best = body;
            }
        }
        return best;
    }
}
