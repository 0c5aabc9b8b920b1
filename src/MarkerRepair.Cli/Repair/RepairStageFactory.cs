using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Cli.Repair;

/// <summary>Builds the stages (relabelling, rigid bodies, skeleton) that run after the filter for a take.</summary>
internal static class RepairStageFactory
{
    /// <summary>
    /// The stage factory for <see cref="TakeRepairer.Repair"/>. With a model, its stages in either mode.
    /// Without one: offline calibrates on the whole take; realtime runs the filter alone (it may not look
    /// at future frames to calibrate).
    /// </summary>
    public static Func<Take, IReadOnlyList<IFrameStage>>? For(RepairMode mode, BodyModel? model)
    {
        if (model is not null)
        {
            return BodyModelStages.ForTake(model);
        }
        return mode == RepairMode.Offline ? BodyModelStages.ForTake(null) : null;
    }
}
