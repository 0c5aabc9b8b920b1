namespace MarkerRepair.NatNet.Transport.Server;

/// <summary>
/// The NatNet requests that would change Motive's state (recording, live/edit mode, timeline, takes,
/// sessions, assets, properties). A relay forwards them upstream only when forwarding is allowed.
/// Names are compared case-insensitively, up to the first comma.
/// </summary>
public static class NatNetForwardedCommands
{
    private static readonly HashSet<string> Names = new(StringComparer.OrdinalIgnoreCase)
    {
        "StartRecording",
        "StopRecording",
        "LiveMode",
        "EditMode",
        "TimelinePlay",
        "TimelineStop",
        "SetPlaybackTakeName",
        "SetRecordTakeName",
        "SetCurrentSession",
        "CurrentSessionName",
        "SetPlaybackStartFrame",
        "SetPlaybackStopFrame",
        "SetPlaybackLooping",
        "SetPlaybackCurrentFrame",
        "SetTakeName",
        "SetProperty",
        "EnableAsset",
        "DisableAsset",
        "RecalibrateAsset",
        "ResetAssetOrientation",
    };

    /// <summary>The command names (e.g. "StartRecording").</summary>
    public static IReadOnlyCollection<string> All => Names;

    /// <summary>True when the request named <paramref name="commandName"/> (text before any comma) would change Motive.</summary>
    public static bool IsMotiveChanging(string commandName)
    {
        ArgumentNullException.ThrowIfNull(commandName);
        var comma = commandName.IndexOf(',', StringComparison.Ordinal);
        return Names.Contains(comma < 0 ? commandName.Trim() : commandName[..comma].Trim());
    }
}
