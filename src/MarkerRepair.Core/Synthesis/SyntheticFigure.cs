using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// The articulated figure behind a synthetic take: 13 rigid segments in a tree rooted at the pelvis
/// (the hand is rigid with the forearm), the segment of each marker, each marker's place in its
/// segment's frame and, when asked for, every segment's world pose per frame. Segment frames at rest:
/// X forward, Y up, Z to the subject's right; world: Y up, right-handed, metres. Immutable; thread-safe.
/// </summary>
public sealed class SyntheticFigure
{
    private readonly string[] _segmentNames;
    private readonly int[] _segmentParents;
    private readonly Vec3[] _jointOffsets;
    private readonly string[] _markerNames;
    private readonly int[] _markerSegments;
    private readonly Vec3[] _markerOffsets;
    private readonly IReadOnlyList<int>[] _groups;
    private readonly Vec3[]? _origins;
    private readonly Quat[]? _rotations;

    internal SyntheticFigure(string markerPrefix, int frameCount, Vec3[]? origins, Quat[]? rotations)
    {
        var segments = FigureDefinition.Segments;
        var markers = FigureDefinition.Markers;
        _segmentNames = new string[segments.Count];
        _segmentParents = new int[segments.Count];
        _jointOffsets = new Vec3[segments.Count];
        for (var s = 0; s < segments.Count; s++)
        {
            _segmentNames[s] = segments[s].Name;
            _segmentParents[s] = segments[s].Parent;
            _jointOffsets[s] = segments[s].JointOffsetMetres;
        }
        _markerNames = new string[markers.Count];
        _markerSegments = new int[markers.Count];
        _markerOffsets = new Vec3[markers.Count];
        var groups = new List<int>[segments.Count];
        for (var s = 0; s < groups.Length; s++)
        {
            groups[s] = [];
        }
        for (var m = 0; m < markers.Count; m++)
        {
            _markerNames[m] = markerPrefix + markers[m].Name;
            _markerSegments[m] = markers[m].Segment;
            _markerOffsets[m] = markers[m].OffsetMetres;
            groups[markers[m].Segment].Add(m);
        }
        _groups = new IReadOnlyList<int>[groups.Length];
        for (var s = 0; s < groups.Length; s++)
        {
            _groups[s] = groups[s].AsReadOnly();
        }
        FrameCount = frameCount;
        _origins = origins;
        _rotations = rotations;
    }

    /// <summary>Number of segments (13).</summary>
    public int SegmentCount => _segmentNames.Length;

    /// <summary>Segment names: Pelvis, Thorax, Head, LUpperArm, LForearm, RUpperArm, RForearm, LThigh,
    /// LShank, LFoot, RThigh, RShank, RFoot.</summary>
    public IReadOnlyList<string> SegmentNames => _segmentNames;

    /// <summary>Parent segment index of each segment; -1 for the root (the pelvis).</summary>
    public IReadOnlyList<int> SegmentParents => _segmentParents;

    /// <summary>Each segment's origin (its joint with the parent: hip, knee, ankle, lumbar, neck, shoulder,
    /// elbow) in the parent's frame, metres; zero for the root. Its length is the bone length.</summary>
    public IReadOnlyList<Vec3> JointOffsetsMetres => _jointOffsets;

    /// <summary>Marker labels in the truth take's order (with the prefix).</summary>
    public IReadOnlyList<string> MarkerNames => _markerNames;

    /// <summary>Segment index of each marker (truth take order).</summary>
    public IReadOnlyList<int> MarkerSegments => _markerSegments;

    /// <summary>Each marker's position in its segment's frame, metres (before soft-tissue wobble and noise).</summary>
    public IReadOnlyList<Vec3> MarkerOffsetsMetres => _markerOffsets;

    /// <summary>The marker indices of each segment (the rigid groups), indexed by segment.</summary>
    public IReadOnlyList<IReadOnlyList<int>> MarkerGroups => _groups;

    /// <summary>Number of frames the poses cover (0 when <see cref="HasPoses"/> is false).</summary>
    public int FrameCount { get; }

    /// <summary>True when per-frame poses were kept (<see cref="SynthOptions.IncludePoses"/>).</summary>
    public bool HasPoses => _origins is not null;

    /// <summary>Index of a segment by name (ordinal), or -1.</summary>
    public int SegmentIndexOf(string name) => Array.IndexOf(_segmentNames, name);

    /// <summary>World position of a segment's origin (its proximal joint centre) in a frame, metres.</summary>
    public Vec3 JointPosition(int frame, int segment) => _origins is null
        ? throw new InvalidOperationException("poses were not kept (SynthOptions.IncludePoses is false)")
        : _origins[PoseIndex(frame, segment)];

    /// <summary>World orientation of a segment in a frame (rotates segment-frame vectors to world).</summary>
    public Quat SegmentRotation(int frame, int segment) => _rotations is null
        ? throw new InvalidOperationException("poses were not kept (SynthOptions.IncludePoses is false)")
        : _rotations[PoseIndex(frame, segment)];

    /// <summary>Where a marker sits in a frame without wobble and noise: the rigid-body ideal, metres.</summary>
    public Vec3 RigidMarkerPosition(int frame, int marker) =>
        JointPosition(frame, _markerSegments[marker]) + SegmentRotation(frame, _markerSegments[marker]).Rotate(_markerOffsets[marker]);

    private int PoseIndex(int frame, int segment)
    {
        if ((uint)frame >= (uint)FrameCount)
        {
            throw new ArgumentOutOfRangeException(nameof(frame), frame, $"frame index outside 0..{FrameCount - 1}");
        }
        if ((uint)segment >= (uint)SegmentCount)
        {
            throw new ArgumentOutOfRangeException(nameof(segment), segment, $"segment index outside 0..{SegmentCount - 1}");
        }
        return frame * SegmentCount + segment;
    }
}
