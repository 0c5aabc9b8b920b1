using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Skeleton;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Model;

/// <summary>
/// Builds the relabel, rigid-body and skeleton stages of a <see cref="RepairSession"/> from a body model,
/// in the order the session runs them. Pass the result to the session's constructor, or
/// <see cref="ForTake"/> as <see cref="TakeRepairer.Repair"/>'s stage factory.
/// </summary>
public static class BodyModelStages
{
    /// <summary>The three stages for a model and a marker layout: <see cref="RelabelStage"/>,
    /// <see cref="RigidBodyStage"/>, <see cref="SkeletonStage"/>.</summary>
    public static IReadOnlyList<IFrameStage> Create(BodyModel model, IReadOnlyList<string> markerNames, RigidBodyStageOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(model);
        var rigid = new RigidBodyStage(model, markerNames, options);
        return [new RelabelStage(model, markerNames, options, rigid), rigid, new SkeletonStage(rigid)];
    }

    /// <summary>
    /// A stage factory for <see cref="TakeRepairer.Repair"/>: the stages of <paramref name="model"/>, or when it
    /// is null, of a model calibrated on the take itself (whole-take calibration: offline mode only, since it
    /// looks at future frames).
    /// </summary>
    public static Func<Take, IReadOnlyList<IFrameStage>> ForTake(BodyModel? model, RigidBodyStageOptions? options = null, CalibrationOptions? calibration = null) =>
        take => Create(model ?? BodyModel.Calibrate(take, calibration), take.MarkerNames, options);
}
