namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>The texts of Motive's CSV layout (Format Version 1.23) that the reader matches and the
/// writer produces. Matching ignores case and surrounding spaces.</summary>
internal static class MotiveCsvLabels
{
    public const string FormatVersion = "Format Version";
    public const string FormatVersionValue = "1.23";
    public const string TakeName = "Take Name";
    public const string TakeNotes = "Take Notes";
    public const string CaptureFrameRate = "Capture Frame Rate";
    public const string ExportFrameRate = "Export Frame Rate";
    public const string CaptureStartTime = "Capture Start Time";
    public const string CaptureStartFrame = "Capture Start Frame";
    public const string TotalFramesInTake = "Total Frames in Take";
    public const string TotalExportedFrames = "Total Exported Frames";
    public const string RotationType = "Rotation Type";
    public const string Quaternion = "Quaternion";
    public const string LengthUnits = "Length Units";
    public const string CoordinateSpace = "Coordinate Space";
    public const string Global = "Global";

    public const string TypeRow = "Type";
    public const string NameRow = "Name";
    public const string IdRow = "ID";
    public const string ParentRow = "Parent";
    public const string Frame = "Frame";
    public const string TimeSeconds = "Time (Seconds)";

    public const string Marker = "Marker";
    public const string RigidBody = "Rigid Body";
    public const string RigidBodyMarker = "Rigid Body Marker";
    public const string Bone = "Bone";
    public const string BoneMarker = "Bone Marker";

    public const string Rotation = "Rotation";
    public const string Position = "Position";
    public const string MeanMarkerError = "Mean Marker Error";
    public const string MarkerQuality = "Marker Quality";

    /// <summary>The column type named by a ",Type" row cell.</summary>
    public static MotiveColumnType ParseType(string text)
    {
        var t = text.Trim();
        if (t.Equals(Marker, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveColumnType.Marker;
        }
        if (t.Equals(RigidBody, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveColumnType.RigidBody;
        }
        if (t.Equals(RigidBodyMarker, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveColumnType.RigidBodyMarker;
        }
        if (t.Equals(Bone, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveColumnType.Bone;
        }
        if (t.Equals(BoneMarker, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveColumnType.BoneMarker;
        }
        return MotiveColumnType.Unknown;
    }

    /// <summary>The Type row text of a column type.</summary>
    public static string TypeText(MotiveColumnType type) => type switch
    {
        MotiveColumnType.Marker => Marker,
        MotiveColumnType.RigidBody => RigidBody,
        MotiveColumnType.RigidBodyMarker => RigidBodyMarker,
        MotiveColumnType.Bone => Bone,
        MotiveColumnType.BoneMarker => BoneMarker,
        _ => string.Empty,
    };

    /// <summary>The slot of a column from its component and axis cells.</summary>
    public static MotiveComponentSlot ParseSlot(string component, string axis)
    {
        var c = component.Trim();
        var a = axis.Trim();
        if (c.Equals(Rotation, StringComparison.OrdinalIgnoreCase))
        {
            return Axis(a, MotiveComponentSlot.RotationX, allowW: true);
        }
        if (c.Equals(Position, StringComparison.OrdinalIgnoreCase))
        {
            return Axis(a, MotiveComponentSlot.PositionX, allowW: false);
        }
        if (c.Equals(MeanMarkerError, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveComponentSlot.MeanMarkerError;
        }
        if (c.Equals(MarkerQuality, StringComparison.OrdinalIgnoreCase))
        {
            return MotiveComponentSlot.MarkerQuality;
        }
        return MotiveComponentSlot.Other;
    }

    private static MotiveComponentSlot Axis(string axis, MotiveComponentSlot x, bool allowW)
    {
        if (axis.Equals("X", StringComparison.OrdinalIgnoreCase))
        {
            return x;
        }
        if (axis.Equals("Y", StringComparison.OrdinalIgnoreCase))
        {
            return x + 1;
        }
        if (axis.Equals("Z", StringComparison.OrdinalIgnoreCase))
        {
            return x + 2;
        }
        if (allowW && axis.Equals("W", StringComparison.OrdinalIgnoreCase))
        {
            return x + 3;
        }
        return MotiveComponentSlot.Other;
    }
}
