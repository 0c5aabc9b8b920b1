namespace MarkerRepair.Takes.C3d;

/// <summary>
/// The frames a file declares. The header holds the first and last frame as 16-bit words (1-based by
/// the specification; some writers, Motive among them, write 0-based numbers starting at 0);
/// POINT:FRAMES holds the count (16-bit, read as unsigned, or a float); files with more than
/// 65535 frames add TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD (two 16-bit words each, low word
/// first). The largest count declared is the one the data section must hold.
/// </summary>
/// <param name="FirstFrame">0-based frame number of the first frame.</param>
/// <param name="FrameCount">Frames declared.</param>
internal readonly record struct C3dFrameRange(long FirstFrame, long FrameCount)
{
    public static C3dFrameRange Resolve(C3dHeader header, C3dParameterSection parameters)
    {
        var first = header.FirstFrameField;
        var last = header.LastFrameField;
        long headerCount = first == 0 && last == 0 ? 0 : last >= first ? last - first + 1 : 0;
        long firstFrame = first == 0 ? 0 : first - 1;
        var count = headerCount;

        var frames = parameters.Find("POINT", "FRAMES")?.GetCount(0);
        if (frames is long f && f > count)
        {
            count = f;
        }

        var start = TrialField(parameters.Find("TRIAL", "ACTUAL_START_FIELD"));
        var end = TrialField(parameters.Find("TRIAL", "ACTUAL_END_FIELD"));
        if (start >= 1 && end >= start)
        {
            var trialCount = end - start + 1;
            if (trialCount >= count)
            {
                count = trialCount;
                firstFrame = start - 1;
            }
        }
        return new C3dFrameRange(firstFrame, count);
    }

    private static long TrialField(C3dParameter? p)
    {
        if (p is null || p.Type != C3dParameterType.Int16 || p.ElementCount < 2)
        {
            return -1;
        }
        return p.GetCount(0)!.Value + (p.GetCount(1)!.Value << 16);
    }
}
