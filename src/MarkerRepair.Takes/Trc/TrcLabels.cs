namespace MarkerRepair.Takes.Trc;

/// <summary>The texts of a TRC header ("PathFileType 4 (X/Y/Z)", OpenSim / Motion Analysis) that
/// the reader matches and the writer produces. Matching ignores case.</summary>
internal static class TrcLabels
{
    public const string PathFileType = "PathFileType";
    public const string PathFileTypeValue = "4";
    public const string PathFileTypeFormat = "(X/Y/Z)";
    public const string PathFileTypeFormatKey = "PathFileTypeFormat";
    public const string FileName = "FileName";
    public const string DataRate = "DataRate";
    public const string CameraRate = "CameraRate";
    public const string NumFrames = "NumFrames";
    public const string NumMarkers = "NumMarkers";
    public const string Units = "Units";
    public const string OrigDataRate = "OrigDataRate";
    public const string OrigDataStartFrame = "OrigDataStartFrame";
    public const string OrigNumFrames = "OrigNumFrames";
    public const string FrameColumn = "Frame#";
    public const string TimeColumn = "Time";
}
