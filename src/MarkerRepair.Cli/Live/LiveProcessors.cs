using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.NatNet.Repair;

namespace MarkerRepair.Cli.Live;

/// <summary>Builds the frame processor of the relay: the repair session over NatNet frames.</summary>
internal static class LiveProcessors
{
    public static (NatNetRepairProcessor Processor, LiveRepairStatus Status) Create(BodyModel? model, RepairOptions? options = null)
    {
        var processor = new NatNetRepairProcessor(options ?? RepairOptions.Default, StageFactory(model));
        return (processor, new LiveRepairStatus(() => processor.MarkersRepairedLastFrame, () => processor.MarkersRepaired));
    }

    /// <summary>The stages of a live session for a marker layout: the model's, when one is given.</summary>
    public static Func<IReadOnlyList<string>, IReadOnlyList<IFrameStage>>? StageFactory(BodyModel? model)
    {
        if (model is null)
        {
            return null;
        }
        return names => BodyModelStages.Create(model, names);
    }
}
