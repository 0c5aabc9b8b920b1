namespace MarkerRepair.Core.Filtering;

/// <summary>What to do with a measurement that failed the jump test, given the run of rejections it extends.</summary>
internal enum ReacquireDecision
{
    /// <summary>Keep rejecting: replace it by the prediction.</summary>
    Reject,

    /// <summary>The run is a real change of velocity continuing the last accepted track: accept it now.</summary>
    AcceptMotion,

    /// <summary>The run is a consistent step that lasted too long to be a spike: accept it as the new track.</summary>
    AcceptStep,
}
