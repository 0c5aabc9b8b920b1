namespace MarkerRepair.Core.Pipeline;

/// <summary>Where in a session's pipeline an <see cref="IFrameStage"/> runs.</summary>
public enum FrameStagePoint
{
    /// <summary>Before detection, after prediction: give returning anonymous markers their labels
    /// (<see cref="RepairContext.Relabel"/>) using <see cref="RepairContext.PredictedPositions"/>.</summary>
    Identify,

    /// <summary>After detection and the filter: fit rigid segments to the trusted markers, offer estimates
    /// (<see cref="RepairContext.OfferEstimate"/>) and reject mis-tracks (<see cref="RepairContext.RejectMeasurement"/>).</summary>
    RigidBody,

    /// <summary>After the rigid-body stages: skeleton joints and IK for hidden segments, offering estimates.</summary>
    Skeleton,
}
