using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Cli.Repair;

/// <summary>The stages (relabelling, rigid bodies, skeleton) that run after the filter for a take.</summary>
internal static class RepairStageFactory
{
    /// <summary>
    /// With a model, its stages in either mode. Without one, realtime learns the model causally from the
    /// frames seen so far (first after 2 s, refined at 4, 8, 16 s, ...), and offline calibrates it on the
    /// whole take. See <see cref="RepairStages"/>.
    /// </summary>
    public static Func<Take, IReadOnlyList<IFrameStage>>? For(RepairMode mode, BodyModel? model) => RepairStages.ForTake(mode, model);
}
