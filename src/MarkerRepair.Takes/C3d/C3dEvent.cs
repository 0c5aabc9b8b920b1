namespace MarkerRepair.Takes.C3d;

/// <summary>One of the (up to 18) events stored in the C3D header.</summary>
/// <param name="TimeSeconds">Event time in seconds from the start of the trial.</param>
/// <param name="DisplayFlag">The header's display byte for the event (0 = on, 1 = off), kept verbatim.</param>
/// <param name="Label">The 4-character label, trimmed.</param>
internal readonly record struct C3dEvent(float TimeSeconds, byte DisplayFlag, string Label);
