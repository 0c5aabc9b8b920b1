using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.NatNet.Repair;

namespace MarkerRepair.Cli.Live;

/// <summary>Builds the frame processor of the relay: the repair session over NatNet frames.</summary>
internal static class LiveProcessors
{
    public static (NatNetRepairProcessor Processor, LiveRepairStatus Status) Create(BodyModel? model, RepairOptions? options = null)
    {
        NatNetRepairProcessor? processor = null;
        processor = new NatNetRepairProcessor(options ?? RepairOptions.Default, names =>
        {
            // The processor infers the rate before it starts a session; 120 Hz only if it could not.
            var rate = processor is { FrameRateHz: > 0 and var r } && double.IsFinite(r) ? r : NatNetRepairProcessor.DefaultFrameRateHz;
            return RepairStages.ForLayout(names, rate, model);
        });
        return (processor, new LiveRepairStatus(() => processor.MarkersRepairedLastFrame, () => processor.MarkersRepaired));
    }
}
