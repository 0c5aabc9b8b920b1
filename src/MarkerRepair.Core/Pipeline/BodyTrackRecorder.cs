using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// Records what a session's rigid-body and skeleton stages solved (<see cref="RepairSession.BodyPoses"/>) into
/// output tracks, frame by frame: per segment (by name) one <see cref="RigidBodyKind.RigidBody"/> track named
/// after the segment (the rigid fit of its own markers, missing where not tracked, with the mean marker error)
/// and one <see cref="RigidBodyKind.Bone"/> track named <c>MarkerRepair:segment</c> (the skeleton pose, tracked
/// or placed, its origin at the joint with its parent segment, whose bone it names as Parent). Names taken by
/// the input's own tracks get a suffix; Ids are decimal integers after the input's. Orientations keep a
/// continuous sign. With a model learned online the segments may change when a model swaps in: a segment first
/// seen later gets tracks missing before; its markers and parent are those of the last model that had it.
/// Allocates when a model swaps in (tracks for new segment names) and, as the tracks fill, a block of storage per
/// 4096 frames of each (<see cref="FrameSeries{T}"/>). The current segments' next blocks are made on a thread-pool
/// thread half a block ahead (<see cref="FrameSeries{T}.Prepare"/>): touching that memory for the first time was most
/// of what recording cost the session's thread (<c>markerrepair bench replay</c>: repair 11.1-11.7 s before, 9.7-9.8 s
/// after), and the second core is idle meanwhile. That takes a task
/// and its closure per 4096 frames, and the blocks of a segment's rigid-body track even where it is not tracked then;
/// nothing else is allocated per frame. Not thread-safe.
/// </summary>
internal sealed class BodyTrackRecorder
{
    /// <summary>The prefix of the bone tracks' names (Motive names bones <c>Skeleton:Bone</c>).</summary>
    internal const string BonePrefix = "MarkerRepair:";

    private readonly int _frames;
    private readonly HashSet<string> _usedNames = new(StringComparer.Ordinal);
    private readonly HashSet<string> _usedIds = new(StringComparer.Ordinal);
    private readonly Dictionary<string, BodySegmentRecord> _byName = new(StringComparer.Ordinal);
    private readonly List<BodySegmentRecord> _records = [];
    private BodySegmentRecord[] _current = [];
    private BodyModel? _model;
    private int _version = -1;
    private int _nextId = 1;
    private Task? _preparing;

    /// <summary>How many frames before a block starts its blocks are made (half a block: 17 s at 120 Hz).</summary>
    private const int PrepareAheadFrames = FrameSeries<Vec3>.BlockFrames / 2;

    /// <summary>Creates a recorder for <paramref name="frames"/> frames beside the tracks <paramref name="existing"/> (the input's).</summary>
    public BodyTrackRecorder(int frames, IReadOnlyList<RigidBodyTrack> existing)
    {
        ArgumentNullException.ThrowIfNull(existing);
        _frames = frames;
        for (var i = 0; i < existing.Count; i++)
        {
            var t = existing[i];
            _usedNames.Add(t.Name);
            _usedIds.Add(t.Id);
            if (int.TryParse(t.Id, NumberStyles.Integer, CultureInfo.InvariantCulture, out var id) && id >= _nextId && id < int.MaxValue)
            {
                _nextId = id + 1;
            }
        }
    }

    /// <summary>Distinct models seen (each swap of a learned model counts).</summary>
    public int ModelVersions { get; private set; }

    /// <summary>The latest work making blocks ahead, or null (for tests).</summary>
    internal Task? Preparing => _preparing;

    /// <summary>The records, in the order their segment names were first seen.</summary>
    public IReadOnlyList<BodySegmentRecord> Records => _records;

    /// <summary>Records frame <paramref name="frame"/> (index) from <paramref name="source"/>, read right after the session processed it.</summary>
    public void Record(IBodyPoseSource source, int frame)
    {
        var model = source.Model;
        if (model is null)
        {
            return;
        }
        if (!ReferenceEquals(model, _model) || source.ModelVersion != _version)
        {
            Rebind(model, source.ModelVersion);
        }
        var rigid = source.RigidPoses;
        var tracked = source.Tracked;
        var error = source.MeanMarkerErrorMetres;
        var skeleton = source.SkeletonPoses;
        var current = _current;
        for (var s = 0; s < current.Length; s++)
        {
            var record = current[s];
            var isTracked = s < tracked.Length && tracked[s] && s < rigid.Length && rigid[s].IsValid;
            if (isTracked)
            {
                record.SetRigid(frame, rigid[s], s < error.Length ? error[s] : double.NaN);
            }
            if (s < skeleton.Length && skeleton[s].IsValid)
            {
                // Without a rigid fit the skeleton pose is the skeleton's placement (Placed says so too).
                record.SetBone(frame, skeleton[s], placed: !isTracked);
            }
        }
        PrepareAhead(current, frame);
    }

    /// <summary>Half a block before the next block starts, has its storage made for every current segment on another
    /// thread (unless the previous such work is still running: the writes then allocate as they need).</summary>
    private void PrepareAhead(BodySegmentRecord[] current, int frame)
    {
        var next = frame + PrepareAheadFrames;
        if ((next & (FrameSeries<Vec3>.BlockFrames - 1)) != 0 || next >= _frames || current.Length == 0 || _preparing is { IsCompleted: false })
        {
            return;
        }
        if (_preparing is { IsFaulted: true } failed)
        {
            // (Out of memory, in practice: said here rather than lost with the task.)
            failed.GetAwaiter().GetResult();
        }
        _preparing = StartPreparing(current, next);
    }

    /// <summary>(Apart from <see cref="PrepareAhead"/>, whose every call would otherwise allocate the closure.)</summary>
    private static Task StartPreparing(BodySegmentRecord[] current, int frame) => Task.Run(() =>
    {
        foreach (var record in current)
        {
            record.Prepare(frame);
        }
    });

    /// <summary>Appends the tracks to <paramref name="output"/> (every rigid body, then every bone, in first-seen order) and summarises them.</summary>
    public IReadOnlyList<BodySegmentSummary> Finish(Take output)
    {
        ArgumentNullException.ThrowIfNull(output);
        // No other thread touches the tracks once they are handed over.
        _preparing?.GetAwaiter().GetResult();
        _preparing = null;
        foreach (var r in _records)
        {
            output.RigidBodies.Add(r.Rigid);
        }
        foreach (var r in _records)
        {
            output.RigidBodies.Add(r.Bone);
        }
        var summaries = new BodySegmentSummary[_records.Count];
        for (var i = 0; i < summaries.Length; i++)
        {
            var r = _records[i];
            var (mean, p95) = ErrorStatisticsMm(r.Rigid.MeanErrorMetres);
            var missing = _frames - r.FramesTracked - r.FramesPlaced;
            summaries[i] = new BodySegmentSummary(r.Segment, r.Rigid.Name, r.Bone.Name, r.Markers, r.FramesTracked, r.FramesPlaced, missing, mean, p95);
        }
        return summaries;
    }

    /// <summary>Mean and 95th percentile (nearest rank) of the finite values, millimetres; NaN when there are none.
    /// The rank is selected, not sorted for: a one-hour take's tracks hold millions of values.</summary>
    internal static (double MeanMm, double P95Mm) ErrorStatisticsMm(IReadOnlyList<float> errorsMetres)
    {
        ArgumentNullException.ThrowIfNull(errorsMetres);
        var values = new double[errorsMetres.Count];
        var count = 0;
        double sum = 0;
        for (var f = 0; f < errorsMetres.Count; f++)
        {
            var e = errorsMetres[f];
            if (float.IsFinite(e))
            {
                values[count++] = e * 1000.0;
                sum += e * 1000.0;
            }
        }
        if (count == 0)
        {
            return (double.NaN, double.NaN);
        }
        var rank = (int)Math.Ceiling(0.95 * count);
        return (sum / count, Select(values.AsSpan(0, count), Math.Clamp(rank, 1, count) - 1));
    }

    /// <summary>The value that would be at <paramref name="k"/> if <paramref name="values"/> were sorted (Hoare's
    /// selection, median of three pivots); reorders <paramref name="values"/>.</summary>
    internal static double Select(Span<double> values, int k)
    {
        var lo = 0;
        var hi = values.Length - 1;
        while (lo < hi)
        {
            var mid = lo + ((hi - lo) >> 1);
            if (values[mid] < values[lo])
            {
                (values[mid], values[lo]) = (values[lo], values[mid]);
            }
            if (values[hi] < values[lo])
            {
                (values[hi], values[lo]) = (values[lo], values[hi]);
            }
            if (values[hi] < values[mid])
            {
                (values[hi], values[mid]) = (values[mid], values[hi]);
            }
            var pivot = values[mid];
            var i = lo;
            var j = hi;
            while (i <= j)
            {
                while (values[i] < pivot)
                {
                    i++;
                }
                while (pivot < values[j])
                {
                    j--;
                }
                if (i <= j)
                {
                    (values[i], values[j]) = (values[j], values[i]);
                    i++;
                    j--;
                }
            }
            if (k <= j)
            {
                hi = j;
            }
            else if (k >= i)
            {
                lo = i;
            }
            else
            {
                return values[k];
            }
        }
        return values[k];
    }

    private void Rebind(BodyModel model, int version)
    {
        _model = model;
        _version = version;
        ModelVersions++;
        var segments = model.Segments;
        var current = new BodySegmentRecord[segments.Count];
        for (var s = 0; s < segments.Count; s++)
        {
            var segment = segments[s];
            if (!_byName.TryGetValue(segment.Name, out var record))
            {
                var rigid = new RigidBodyTrack(UniqueName(segment.Name), NextId(), RigidBodyKind.RigidBody, _frames) { HasMeanError = true };
                var bone = new RigidBodyTrack(UniqueName(BonePrefix + segment.Name), NextId(), RigidBodyKind.Bone, _frames);
                record = new BodySegmentRecord(segment.Name, rigid, bone);
                _byName.Add(segment.Name, record);
                _records.Add(record);
            }
            var markers = new string[segment.Markers.Count];
            for (var k = 0; k < markers.Length; k++)
            {
                markers[k] = segment.Markers[k].Name;
            }
            record.Markers = markers;
            var joint = model.ParentJoint[s];
            record.BoneOriginLocal = joint >= 0 ? model.Joints[joint].CentreInChildMetres : Vec3.Zero;
            current[s] = record;
        }
        for (var s = 0; s < segments.Count; s++)
        {
            var parent = model.ParentSegment[s];
            current[s].Bone.Parent = parent >= 0 ? current[parent].Bone.Name : null;
        }
        _current = current;
    }

    private string UniqueName(string name)
    {
        var candidate = name;
        for (var k = 2; !_usedNames.Add(candidate); k++)
        {
            candidate = string.Create(CultureInfo.InvariantCulture, $"{name} (MarkerRepair {k})");
        }
        return candidate;
    }

    private string NextId()
    {
        string id;
        do
        {
            id = _nextId.ToString(CultureInfo.InvariantCulture);
            _nextId++;
        }
        while (!_usedIds.Add(id));
        return id;
    }
}
