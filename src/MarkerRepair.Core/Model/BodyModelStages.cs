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
        take => model is not null ? Create(model, take.MarkerNames, options) : CalibratedOrNone(take, options, calibration);

    /// <summary>The stages of a model calibrated on the whole take, or none when the take gives no model: no marker or no
    /// frame (a Motive export of rigid bodies only), or no rigid group in it. The repair then goes on with the filter (and
    /// the donor fills), as realtime does until its online calibration finds a model.</summary>
    private static IReadOnlyList<IFrameStage> CalibratedOrNone(Take take, RigidBodyStageOptions? options, CalibrationOptions? calibration)
    {
        if (take.FrameCount == 0 || take.MarkerCount == 0)
        {
            return [];
        }
        BodyModel model;
        try
        {
            model = BodyModel.Calibrate(take, calibration);
        }
        catch (BodyModelException)
        {
            return [];
        }
        return model.Segments.Count == 0 ? [] : Create(model, take.MarkerNames, options);
    }
}
