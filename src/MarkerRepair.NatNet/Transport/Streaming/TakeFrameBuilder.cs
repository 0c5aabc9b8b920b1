using System.Globalization;
using System.Numerics;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Streaming;

/// <summary>
/// Turns a <see cref="Take"/> into NatNet model definitions and frames, as Motive would stream it:
/// <list type="bullet">
/// <item>one marker set per asset prefix (<c>Derrick:LASI</c> goes to set <c>Derrick</c> as <c>LASI</c>;
/// labels without a prefix go to <see cref="TakeFrameBuilderOptions.UnprefixedMarkerSetName"/>), in order of
/// first appearance, plus Motive's <c>all</c> set (full labels) unless turned off;</item>
/// <item>labeled markers with stable ids <c>model &lt;&lt; 16 | marker</c>: the model id of a set is the id of
/// the rigid body of the same name when there is one, otherwise the next unused id from 1; the marker id is
/// the 1-based index within its set (<see cref="LabeledMarkerId"/>). Present markers carry
/// <c>PointCloudSolved | HasModel</c> and the take's residual (metres, 0 when none); missing ones are left
/// out of the labeled list and sent as (0, 0, 0) in their marker set, as Motive does;</item>
/// <item>the take's rigid bodies (ids from their ID text, or from 1), tracking-valid when the pose is present,
/// with marker offsets from the first frame where the body and marker are both present. Bones are not sent.</item>
/// </list>
/// Positions in metres; Z-up takes are rotated to Y-up unless told otherwise. <see cref="Fill"/> allocates
/// nothing. Not thread-safe.
/// </summary>
public sealed class TakeFrameBuilder
{
    private static readonly Quat ZUpToYUp = Quat.FromAxisAngle(new Vec3(1, 0, 0), -Math.PI / 2);

    private readonly Take _take;
    private readonly TakeFrameBuilderOptions _options;
    private readonly bool _rotate;
    private readonly string[] _setNames;
    private readonly int[][] _setMarkers;
    private readonly int[] _labeledIds;
    private readonly RigidBodyTrack[] _bodies;
    private readonly int[] _bodyIds;

    /// <summary>Builds the layout of <paramref name="take"/>.</summary>
    public TakeFrameBuilder(Take take, TakeFrameBuilderOptions? options = null)
    {
        ArgumentNullException.ThrowIfNull(take);
        _take = take;
        _options = options ?? new TakeFrameBuilderOptions();
        _rotate = _options.ConvertZUpToYUp && take.UpAxis == UpAxis.Z;

        _bodies = _options.IncludeRigidBodies ? take.RigidBodies.Where(b => b.Kind == RigidBodyKind.RigidBody).ToArray() : [];
        _bodyIds = new int[_bodies.Length];
        var used = new HashSet<int>();
        for (var i = 0; i < _bodies.Length; i++)
        {
            _bodyIds[i] = int.TryParse(_bodies[i].Id, NumberStyles.Integer, CultureInfo.InvariantCulture, out var id) && id > 0 && used.Add(id)
                ? id
                : 0;
        }
        for (var i = 0; i < _bodies.Length; i++)
        {
            if (_bodyIds[i] == 0)
            {
                _bodyIds[i] = NextFree(used);
            }
        }

        var setOrder = new List<string>();
        var setMembers = new Dictionary<string, List<int>>(StringComparer.Ordinal);
        var shortNames = new string[take.MarkerCount];
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var label = take.MarkerNames[m];
            var colon = label.IndexOf(':', StringComparison.Ordinal);
            var set = colon > 0 ? label[..colon] : _options.UnprefixedMarkerSetName;
            shortNames[m] = colon > 0 ? label[(colon + 1)..] : label;
            if (!setMembers.TryGetValue(set, out var list))
            {
                setMembers[set] = list = [];
                setOrder.Add(set);
            }
            list.Add(m);
        }
        _setNames = [.. setOrder];
        _setMarkers = new int[_setNames.Length][];
        _labeledIds = new int[take.MarkerCount];
        ModelIds = new int[_setNames.Length];
        var descriptions = new List<DataDescription>();
        for (var s = 0; s < _setNames.Length; s++)
        {
            var members = setMembers[_setNames[s]];
            _setMarkers[s] = [.. members];
            var body = Array.FindIndex(_bodies, b => string.Equals(b.Name, _setNames[s], StringComparison.Ordinal));
            ModelIds[s] = body >= 0 ? _bodyIds[body] : NextFree(used);
            var names = new string[members.Count];
            for (var k = 0; k < members.Count; k++)
            {
                names[k] = shortNames[members[k]];
                _labeledIds[members[k]] = LabeledMarker.MakeId(ModelIds[s], k + 1);
            }
            descriptions.Add(new MarkerSetDescription(_setNames[s], names));
        }
        if (_options.IncludeAllMarkerSet && take.MarkerCount > 0)
        {
            descriptions.Add(new MarkerSetDescription("all", [.. take.MarkerNames]));
        }
        for (var i = 0; i < _bodies.Length; i++)
        {
            descriptions.Add(DescribeBody(_bodies[i], _bodyIds[i]));
        }
        ModelDefinitions = new ModelDefinitionsMessage(descriptions);
    }

    /// <summary>The model definitions to serve.</summary>
    public ModelDefinitionsMessage ModelDefinitions { get; }

    /// <summary>The take.</summary>
    public Take Take => _take;

    /// <summary>Frames in the take.</summary>
    public int FrameCount => _take.FrameCount;

    /// <summary>The take's frame rate, Hz.</summary>
    public double FrameRateHz => _take.FrameRateHz;

    /// <summary>Marker set names, in order (without "all").</summary>
    public IReadOnlyList<string> MarkerSetNames => _setNames;

    /// <summary>The model id of each marker set (same order as <see cref="MarkerSetNames"/>).</summary>
    public int[] ModelIds { get; }

    /// <summary>True when positions are rotated from Z-up to Y-up.</summary>
    public bool RotatesZUpToYUp => _rotate;

    /// <summary>The labeled-marker id (<c>model &lt;&lt; 16 | marker</c>) of take marker <paramref name="markerIndex"/>.</summary>
    public int LabeledMarkerId(int markerIndex) => _labeledIds[markerIndex];

    /// <summary>The take marker index of a labeled-marker id, or -1 (linear search; not for the hot path).</summary>
    public int MarkerIndexOf(int labeledMarkerId) => Array.IndexOf(_labeledIds, labeledMarkerId);

    /// <summary>Fills <paramref name="frame"/> with take frame <paramref name="frameIndex"/>. No allocation once the
    /// frame's arrays have grown to the take's size.</summary>
    /// <param name="frameIndex">0-based index into the take.</param>
    /// <param name="frame">The reusable frame (cleared first).</param>
    /// <param name="frameNumber">The frame number to send.</param>
    /// <param name="timestampSeconds">The frame timestamp to send, seconds.</param>
    public void Fill(int frameIndex, FrameOfData frame, int frameNumber, double timestampSeconds)
    {
        ArgumentNullException.ThrowIfNull(frame);
        var positions = _take.Frame(frameIndex);
        var residuals = _take.Residuals;
        var rowStart = frameIndex * _take.MarkerCount;
        frame.Clear();
        frame.FrameNumber = frameNumber;
        frame.Timestamp = timestampSeconds;
        for (var s = 0; s < _setNames.Length; s++)
        {
            var members = _setMarkers[s];
            var first = frame.MarkerSetMarkers.Count;
            var span = frame.MarkerSetMarkers.Append(members.Length);
            for (var k = 0; k < members.Length; k++)
            {
                var p = positions[members[k]];
                span[k] = p.IsValid ? ToWire(p) : Vector3.Zero;
            }
            frame.MarkerSets.Add(new FrameMarkerSet(_setNames[s], first, members.Length));
        }
        if (_options.IncludeAllMarkerSet && _take.MarkerCount > 0)
        {
            var first = frame.MarkerSetMarkers.Count;
            var span = frame.MarkerSetMarkers.Append(_take.MarkerCount);
            for (var m = 0; m < span.Length; m++)
            {
                span[m] = positions[m].IsValid ? ToWire(positions[m]) : Vector3.Zero;
            }
            frame.MarkerSets.Add(new FrameMarkerSet("all", first, _take.MarkerCount));
        }
        for (var m = 0; m < positions.Length; m++)
        {
            var p = positions[m];
            if (!p.IsValid)
            {
                continue;
            }
            var residual = residuals is null ? 0f : residuals[rowStart + m];
            frame.LabeledMarkers.Add(new LabeledMarker(
                _labeledIds[m],
                ToWire(p),
                _options.MarkerSizeMetres,
                LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel,
                float.IsFinite(residual) ? residual : 0f));
        }
        for (var b = 0; b < _bodies.Length; b++)
        {
            var body = _bodies[b];
            var p = body.Positions[frameIndex];
            var q = body.Rotations[frameIndex];
            var error = body.MeanErrorMetres[frameIndex];
            if (p.IsValid && q.IsValid)
            {
                frame.AddRigidBody(new RigidBodyData(_bodyIds[b], ToWire(p), ToWire(q), float.IsFinite(error) ? error : 0f, RigidBodyParams.TrackingValid));
            }
            else
            {
                frame.AddRigidBody(new RigidBodyData(_bodyIds[b], Vector3.Zero, Quaternion.Identity, 0f, RigidBodyParams.None));
            }
        }
    }

    private RigidBodyDescription DescribeBody(RigidBodyTrack body, int id)
    {
        var markers = new RigidBodyMarkerDescription[body.Markers.Count];
        for (var k = 0; k < markers.Length; k++)
        {
            var track = body.Markers[k];
            var offset = Vector3.Zero;
            for (var f = 0; f < _take.FrameCount; f++)
            {
                if (body.Positions[f].IsValid && body.Rotations[f].IsValid && track.Positions[f].IsValid)
                {
                    var local = body.Rotations[f].Normalized().Conjugate().Rotate(track.Positions[f] - body.Positions[f]);
                    offset = new Vector3((float)local.X, (float)local.Y, (float)local.Z);
                    break;
                }
            }
            var colon = track.Name.IndexOf(':', StringComparison.Ordinal);
            markers[k] = new RigidBodyMarkerDescription(offset, 0, colon >= 0 ? track.Name[(colon + 1)..] : track.Name);
        }
        return new RigidBodyDescription(body.Name, id, -1, Vector3.Zero, markers);
    }

    private Vector3 ToWire(Vec3 p) => _rotate
        ? new Vector3((float)p.X, (float)p.Z, (float)-p.Y)
        : new Vector3((float)p.X, (float)p.Y, (float)p.Z);

    private Quaternion ToWire(Quat q)
    {
        if (_rotate)
        {
            q = ZUpToYUp * q;
        }
        return new Quaternion((float)q.X, (float)q.Y, (float)q.Z, (float)q.W);
    }

    private static int NextFree(HashSet<int> used)
    {
        var id = 1;
        while (!used.Add(id))
        {
            id++;
        }
        return id;
    }
}
