namespace MarkerRepair.Cli.Live;

/// <summary>What the status line shows of the repair: markers repaired in the last frame and in all.</summary>
internal sealed class LiveRepairStatus(Func<long> lastFrame, Func<long> total)
{
    public long LastFrameRepaired => lastFrame();

    public long TotalRepaired => total();
}
