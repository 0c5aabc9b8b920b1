using System.Numerics;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using static MarkerRepair.NatNet.Repair.WireValues;

namespace MarkerRepair.NatNet.Repair;

/// <summary>
/// Puts a session's solved segments into the frames a <see cref="NatNetRepairProcessor"/> rebroadcasts, as NatNet
/// rigid bodies and one skeleton, and describes them for the model definitions (see <see cref="NatNetBodyOptions"/>
/// for names, ids and conventions). <see cref="Sync"/> rebuilds the asset table when the model, its version, the
/// layout or the upstream's definitions change (rare; allocates); <see cref="Write"/> appends this frame's bodies
/// and allocates nothing once the frame's arrays have grown to fit. Not thread-safe: the processor's thread.
/// </summary>
internal sealed class BodyBroadcaster
{
    private readonly NatNetSkeletonCoordinates _coordinates;

    private BodyModel? _model;
    private int _modelVersion;
    private MarkerLayout? _layout;
    private ModelDefinitionsMessage? _upstream;
    private bool _synced;

    private int _segmentCount;
    private int _rigidCount;
    private int _skeletonId = -1;
    private int[] _ids = [];
    private int[] _parent = [];
    private Vec3[] _proximal = [];
    private Vector3[] _boneOffset = [];
    private int[] _markerStart = [0];
    private int[] _markerSlots = [];
    private RigidBodyData[] _bones = [];
    private RigidTransform[] _boneGlobal = [];
    private RigidBodyMarker[] _legacy = [];

    public BodyBroadcaster(NatNetSkeletonCoordinates coordinates) => _coordinates = coordinates;

    /// <summary>Our descriptions (rigid bodies, then the skeleton when the model has joints); empty without a model.</summary>
    public IReadOnlyList<DataDescription> Descriptions { get; private set; } = [];

    /// <summary>Follows the session's current model; true when the assets changed (clients should fetch the definitions again).</summary>
    public bool Sync(IBodyPoseSource? poses, MarkerLayout layout, ModelDefinitionsMessage? upstream)
    {
        var model = poses?.Model;
        var version = model is null ? 0 : poses!.ModelVersion;
        if (_synced && ReferenceEquals(model, _model) && version == _modelVersion && ReferenceEquals(layout, _layout) && ReferenceEquals(upstream, _upstream))
        {
            return false;
        }
        var first = !_synced;
        var modelChanged = !ReferenceEquals(model, _model) || version != _modelVersion || !ReferenceEquals(layout, _layout);
        var oldIds = _ids.AsSpan(0, _rigidCount).ToArray();
        var oldSkeleton = _skeletonId;
        _synced = true;
        _model = model;
        _modelVersion = version;
        _layout = layout;
        _upstream = upstream;
        Rebuild(model, layout, upstream);
        if (first)
        {
            return model is not null;
        }
        return modelChanged || oldSkeleton != _skeletonId || !oldIds.AsSpan().SequenceEqual(_ids.AsSpan(0, _rigidCount));
    }

    /// <summary>Appends this frame's rigid bodies and skeleton to <paramref name="frame"/> (after the upstream's own).</summary>
    public void Write(FrameOfData frame, IBodyPoseSource poses, MarkerFrame mf, MarkerLayout layout, ReadOnlySpan<float> markerSize)
    {
        if (_segmentCount == 0)
        {
            return;
        }
        var rigid = poses.RigidPoses;
        var skeleton = poses.SkeletonPoses;
        if (rigid.Length < _segmentCount)
        {
            return;
        }
        var tracked = poses.Tracked;
        var errors = poses.MeanMarkerErrorMetres;
        var placed = poses.Placed;
        var positions = mf.Positions;
        var provenance = mf.Provenance;

        for (var s = 0; s < _rigidCount; s++)
        {
            var isTracked = s < tracked.Length && tracked[s];
            var pose = rigid[s];
            if (!pose.IsValid && s < skeleton.Length)
            {
                pose = skeleton[s];
            }
            var error = isTracked && s < errors.Length && double.IsFinite(errors[s]) ? (float)errors[s] : 0f;
            var count = 0;
            for (var k = _markerStart[s]; k < _markerStart[s + 1]; k++)
            {
                var slot = _markerSlots[k];
                if (slot >= 0 && provenance[slot] != SampleProvenance.Unavailable && positions[slot].IsValid)
                {
                    _legacy[count++] = new RigidBodyMarker(ToVector3(positions[slot]), layout.IdOf(slot), markerSize[slot]);
                }
            }
            frame.AddRigidBody(Body(_ids[s], pose, error, isTracked), _legacy.AsSpan(0, count));
        }

        if (_skeletonId < 0)
        {
            return;
        }
        for (var s = 0; s < _segmentCount; s++)
        {
            var g = s < skeleton.Length ? skeleton[s] : RigidTransform.Missing;
            _boneGlobal[s] = g.IsValid ? new RigidTransform(g.Rotation, g.Apply(_proximal[s])) : RigidTransform.Missing;
        }
        for (var s = 0; s < _segmentCount; s++)
        {
            var isTracked = s < tracked.Length && tracked[s];
            var valid = isTracked || (s < placed.Length && placed[s]);
            var error = isTracked && s < errors.Length && double.IsFinite(errors[s]) ? (float)errors[s] : 0f;
            var id = LabeledMarker.MakeId(_skeletonId, s + 1);
            var g = _boneGlobal[s];
            var p = _parent[s];
            if (_coordinates == NatNetSkeletonCoordinates.Global || p < 0)
            {
                _bones[s] = Body(id, g, error, valid && g.IsValid);
                continue;
            }
            var parent = _boneGlobal[p];
            if (!g.IsValid || !parent.IsValid)
            {
                _bones[s] = new RigidBodyData(id, _boneOffset[s], Quaternion.Identity, 0f, RigidBodyParams.None);
                continue;
            }
            var local = new RigidTransform(parent.Rotation.Conjugate() * g.Rotation, parent.ApplyInverse(g.Translation));
            _bones[s] = Body(id, local, error, valid);
        }
        frame.AddSkeleton(_skeletonId, _bones.AsSpan(0, _segmentCount));
    }

    private static RigidBodyData Body(int id, in RigidTransform pose, float error, bool valid)
    {
        var flags = valid ? RigidBodyParams.TrackingValid : RigidBodyParams.None;
        return pose.IsValid
            ? new RigidBodyData(id, ToVector3(pose.Translation), ToQuaternion(pose.Rotation), error, flags)
            : new RigidBodyData(id, Vector3.Zero, Quaternion.Identity, error, flags);
    }

    private void Rebuild(BodyModel? model, MarkerLayout layout, ModelDefinitionsMessage? upstream)
    {
        _segmentCount = 0;
        _rigidCount = 0;
        _skeletonId = -1;
        if (model is null)
        {
            Descriptions = [];
            return;
        }
        var segments = model.Segments;
        var n = Math.Min(segments.Count, 0xFFFF);
        var used = new HashSet<int>();
        if (upstream is not null)
        {
            foreach (var d in upstream.Descriptions)
            {
                switch (d)
                {
                    case RigidBodyDescription rb:
                        used.Add(rb.Id);
                        break;
                    case SkeletonDescription sk:
                        used.Add(sk.Id);
                        break;
                    case AssetDescription asset:
                        used.Add(asset.Id);
                        break;
                }
            }
        }
        var next = NatNetBodyOptions.FirstAssetId;
        int NextFree()
        {
            while (next <= NatNetBodyOptions.LastAssetId && used.Contains(next))
            {
                next++;
            }
            return next <= NatNetBodyOptions.LastAssetId ? next++ : -1;
        }

        _parent = new int[n];
        Array.Fill(_parent, -1);
        _proximal = new Vec3[n];
        var centreInParent = new Vec3[n];
        var joints = 0;
        foreach (var j in model.Joints)
        {
            var p = model.IndexOfSegment(j.Parent);
            var c = model.IndexOfSegment(j.Child);
            if ((uint)p < (uint)n && (uint)c < (uint)n)
            {
                _parent[c] = p;
                _proximal[c] = j.CentreInChildMetres;
                centreInParent[c] = j.CentreInParentMetres;
                joints++;
            }
        }

        if (joints > 0)
        {
            _skeletonId = NextFree();
        }
        _ids = new int[n];
        var rigidCount = 0;
        for (var s = 0; s < n; s++)
        {
            var id = NextFree();
            if (id < 0)
            {
                break;
            }
            _ids[s] = id;
            rigidCount++;
        }

        var slotByName = new Dictionary<string, int>(layout.SlotCount, StringComparer.Ordinal);
        for (var i = 0; i < layout.SlotCount; i++)
        {
            slotByName.TryAdd(layout.Names[i], i);
        }
        _markerStart = new int[n + 1];
        var slots = new List<int>();
        var descriptions = new List<DataDescription>(rigidCount + 1);
        var maxMarkers = 0;
        for (var s = 0; s < n; s++)
        {
            _markerStart[s] = slots.Count;
            var markers = segments[s].Markers;
            var described = new List<RigidBodyMarkerDescription>(markers.Count);
            foreach (var m in markers)
            {
                slots.Add(slotByName.TryGetValue(m.Name, out var slot) ? slot : -1);
                if (m.LocalPositionMetres.IsValid)
                {
                    described.Add(new RigidBodyMarkerDescription(ToVector3(m.LocalPositionMetres), 0, m.Name));
                }
            }
            maxMarkers = Math.Max(maxMarkers, markers.Count);
            if (s < rigidCount)
            {
                descriptions.Add(new RigidBodyDescription(NatNetBodyOptions.RigidBodyNamePrefix + segments[s].Name, _ids[s], -1, Vector3.Zero, described));
            }
        }
        _markerStart[n] = slots.Count;
        _markerSlots = [.. slots];
        _legacy = new RigidBodyMarker[maxMarkers];

        _boneOffset = new Vector3[n];
        if (_skeletonId >= 0)
        {
            var bones = new RigidBodyDescription[n];
            for (var s = 0; s < n; s++)
            {
                var p = _parent[s];
                _boneOffset[s] = p < 0 ? Vector3.Zero : ToVector3(centreInParent[s] - _proximal[p]);
                bones[s] = new RigidBodyDescription(segments[s].Name, s + 1, p + 1, _boneOffset[s], []);
            }
            descriptions.Add(new SkeletonDescription(NatNetBodyOptions.SkeletonName, _skeletonId, bones));
        }
        _bones = new RigidBodyData[n];
        _boneGlobal = new RigidTransform[n];
        _segmentCount = n;
        _rigidCount = rigidCount;
        Descriptions = descriptions;
    }
}
