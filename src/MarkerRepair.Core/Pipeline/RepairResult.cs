using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// The result of <see cref="TakeRepairer.Repair"/>: the repaired take (same markers, order and frames as
/// the input; positions in metres; <see cref="Take.Provenance"/> set for every sample;
/// <see cref="Take.Residuals"/> keeping the input residual for measured samples and holding the estimate's
/// standard deviation in metres for filled and corrected ones, NaN for unavailable ones), per-marker counts
/// and the events, for the report. Immutable once returned.
/// </summary>
public sealed class RepairResult
{
    internal RepairResult(Take output, RepairMode mode, MarkerRepairCounts[] counts, List<RepairEvent> events, long droppedEvents)
    {
        Output = output;
        Mode = mode;
        Counts = counts;
        Events = events;
        DroppedEvents = droppedEvents;
        int measured = 0, filled = 0, corrected = 0, unavailable = 0;
        foreach (var c in counts)
        {
            measured += c.Measured;
            filled += c.Filled;
            corrected += c.Corrected;
            unavailable += c.Unavailable;
        }
        Totals = new MarkerRepairCounts("(all)", measured, filled, corrected, unavailable);
    }

    /// <summary>The repaired take.</summary>
    public Take Output { get; }

    /// <summary>The mode used.</summary>
    public RepairMode Mode { get; }

    /// <summary>Per marker, in the take's marker order.</summary>
    public IReadOnlyList<MarkerRepairCounts> Counts { get; }

    /// <summary>The counts summed over all markers.</summary>
    public MarkerRepairCounts Totals { get; }

    /// <summary>Every event, in frame order (marker indices are the take's).</summary>
    public IReadOnlyList<RepairEvent> Events { get; }

    /// <summary>Events lost because a frame produced more than the session's buffer holds (normally 0).</summary>
    public long DroppedEvents { get; }
}
