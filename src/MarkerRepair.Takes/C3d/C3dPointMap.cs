using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Matches a take's markers and frames to the points and frames of the C3D document it came from, so
/// that camera masks, descriptions and analog data follow the right marker and frame even after
/// markers were renamed, added or removed, or frames trimmed. Markers match by label (by position
/// when every label is unchanged); frames by frame number.
/// </summary>
internal sealed class C3dPointMap
{
    private readonly int[] _docPoint;
    private readonly long _frameShift;
    private readonly int _docFrames;

    public C3dPointMap(Take take, C3dDocument? doc)
    {
        _docPoint = new int[take.MarkerCount];
        Array.Fill(_docPoint, -1);
        if (doc is null)
        {
            _docFrames = 0;
            return;
        }
        _docFrames = doc.FrameCount;
        _frameShift = (long)take.FirstFrame - doc.FirstFrame;
        var identical = take.MarkerCount == doc.PointCount;
        for (var m = 0; identical && m < take.MarkerCount; m++)
        {
            identical = string.Equals(take.MarkerNames[m], doc.PointLabels[m], StringComparison.Ordinal);
        }
        if (identical)
        {
            for (var m = 0; m < _docPoint.Length; m++)
            {
                _docPoint[m] = m;
            }
            return;
        }
        var byLabel = new Dictionary<string, int>(StringComparer.Ordinal);
        for (var p = 0; p < doc.PointCount; p++)
        {
            byLabel.TryAdd(doc.PointLabels[p], p);
        }
        for (var m = 0; m < _docPoint.Length; m++)
        {
            _docPoint[m] = byLabel.TryGetValue(take.MarkerNames[m], out var p) ? p : -1;
        }
    }

    /// <summary>The document point of take marker <paramref name="marker"/>, or -1.</summary>
    public int DocPoint(int marker) => _docPoint[marker];

    /// <summary>The document frame index of take frame index <paramref name="frame"/>, or -1.</summary>
    public int DocFrame(int frame)
    {
        var f = frame + _frameShift;
        return f >= 0 && f < _docFrames ? (int)f : -1;
    }
}
