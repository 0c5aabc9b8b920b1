using System.Globalization;
using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Bench;

/// <summary>
/// Synthetic NatNet frames for the relay benchmark, laid out as Motive streams them: actors of up to
/// <c>markersPerActor</c> markers, one marker set per actor (<c>Actor1</c>, ...) plus <c>all</c>, labeled
/// ids <c>actor &lt;&lt; 16 | (k + 1)</c> (actor ids from 1, the rule <see cref="Repair.MarkerLayout"/> reads
/// back). Actors walk circles (1 m/s or so) while their markers turn and sway; each marker is hidden for
/// <c>occludedFraction</c> of every two seconds (staggered), left out of the labeled list and sent as
/// (0, 0, 0) in its set, so the repair has work on every frame. Positions in metres, Y-up. Deterministic;
/// <see cref="Fill"/> allocates nothing. Not thread-safe.
/// </summary>
internal sealed class BenchFrameSource
{
    private const float MarkerSizeMetres = 0.014f;
    private const float ResidualMetres = 0.0002f;

    private readonly double _rateHz;
    private readonly int _markers;
    private readonly int _perActor;
    private readonly string[] _setNames;
    private readonly Vector3[] _offsets;
    private readonly double[] _phase;
    private readonly int _cycleFrames;
    private readonly int _hiddenFrames;
    private readonly Vector3[] _scratch;

    public BenchFrameSource(int markers, double rateHz, int markersPerActor = 50, double occludedFraction = 0.05)
    {
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(markers);
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(markersPerActor);
        if (!(rateHz > 0) || !double.IsFinite(rateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(rateHz), rateHz, "the rate must be positive (Hz)");
        }
        if (!(occludedFraction >= 0 && occludedFraction < 1))
        {
            throw new ArgumentOutOfRangeException(nameof(occludedFraction), occludedFraction, "the occluded fraction must be in [0, 1)");
        }
        _rateHz = rateHz;
        _markers = markers;
        _perActor = markersPerActor;
        ActorCount = (markers + markersPerActor - 1) / markersPerActor;
        _setNames = new string[ActorCount];
        _offsets = new Vector3[markers];
        _phase = new double[markers];
        _scratch = new Vector3[markers];
        _cycleFrames = Math.Max(1, (int)Math.Round(2.0 * rateHz));
        _hiddenFrames = (int)Math.Round(_cycleFrames * occludedFraction);

        var descriptions = new List<DataDescription>();
        var allNames = new string[markers];
        for (var a = 0; a < ActorCount; a++)
        {
            _setNames[a] = string.Create(CultureInfo.InvariantCulture, $"Actor{a + 1}");
            var count = MarkersOf(a);
            var names = new string[count];
            for (var k = 0; k < count; k++)
            {
                names[k] = string.Create(CultureInfo.InvariantCulture, $"M{k + 1:00}");
                allNames[a * _perActor + k] = _setNames[a] + ":" + names[k];
            }
            descriptions.Add(new MarkerSetDescription(_setNames[a], names));
        }
        descriptions.Add(new MarkerSetDescription(Repair.MarkerLayout.AllMarkerSetName, allNames));
        Definitions = new ModelDefinitionsMessage(descriptions);

        // Markers on a body-sized ellipsoid (golden-angle spiral), each swaying at its own phase.
        var golden = Math.PI * (3 - Math.Sqrt(5));
        for (var j = 0; j < markers; j++)
        {
            var k = j % _perActor;
            var y = 1 - 2 * (k + 0.5) / _perActor;
            var r = Math.Sqrt(1 - y * y);
            var theta = golden * k;
            _offsets[j] = new Vector3((float)(0.25 * r * Math.Cos(theta)), (float)(0.8 * y + 0.9), (float)(0.15 * r * Math.Sin(theta)));
            _phase[j] = 0.37 * j;
        }
    }

    /// <summary>Number of actors (marker sets besides <c>all</c>).</summary>
    public int ActorCount { get; }

    /// <summary>Model definitions: one marker set per actor, then <c>all</c>.</summary>
    public ModelDefinitionsMessage Definitions { get; }

    /// <summary>The labeled id of global marker <paramref name="j"/>.</summary>
    public int IdOf(int j) => LabeledMarker.MakeId(j / _perActor + 1, j % _perActor + 1);

    /// <summary>True when marker <paramref name="j"/> is hidden in frame <paramref name="frameNumber"/>.</summary>
    public bool IsHidden(int j, int frameNumber) => _hiddenFrames > 0 && (int)(((long)frameNumber + j * 7919L) % _cycleFrames) < _hiddenFrames;

    /// <summary>Fills <paramref name="frame"/> (cleared first) with frame <paramref name="frameNumber"/>; timestamp = number / rate.</summary>
    public void Fill(FrameOfData frame, int frameNumber)
    {
        ArgumentNullException.ThrowIfNull(frame);
        var t = frameNumber / _rateHz;
        frame.Clear();
        frame.FrameNumber = frameNumber;
        frame.Timestamp = t;
        for (var j = 0; j < _markers; j++)
        {
            _scratch[j] = PositionOf(j, t);
        }
        for (var a = 0; a < ActorCount; a++)
        {
            var first = a * _perActor;
            var count = MarkersOf(a);
            var start = frame.MarkerSetMarkers.Count;
            var span = frame.MarkerSetMarkers.Append(count);
            for (var k = 0; k < count; k++)
            {
                span[k] = IsHidden(first + k, frameNumber) ? Vector3.Zero : _scratch[first + k];
            }
            frame.MarkerSets.Add(new FrameMarkerSet(_setNames[a], start, count));
        }
        {
            var start = frame.MarkerSetMarkers.Count;
            var span = frame.MarkerSetMarkers.Append(_markers);
            for (var j = 0; j < _markers; j++)
            {
                span[j] = IsHidden(j, frameNumber) ? Vector3.Zero : _scratch[j];
            }
            frame.MarkerSets.Add(new FrameMarkerSet(Repair.MarkerLayout.AllMarkerSetName, start, _markers));
        }
        for (var j = 0; j < _markers; j++)
        {
            if (!IsHidden(j, frameNumber))
            {
                frame.LabeledMarkers.Add(new LabeledMarker(IdOf(j), _scratch[j], MarkerSizeMetres,
                    LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, ResidualMetres));
            }
        }
    }

    private int MarkersOf(int actor) => Math.Min(_perActor, _markers - actor * _perActor);

    private Vector3 PositionOf(int j, double t)
    {
        var actor = j / _perActor;
        var heading = 2 * Math.PI * t / 8.0 + actor * 1.1;
        var radius = 1.2 + 0.5 * actor;
        var cx = radius * Math.Cos(heading);
        var cz = radius * Math.Sin(heading);
        var turn = heading + Math.PI / 2;
        var o = _offsets[j];
        var sway = 0.05 * Math.Sin(2 * Math.PI * 1.1 * t + _phase[j]);
        var (s, c) = Math.SinCos(turn);
        var x = cx + c * o.X - s * o.Z;
        var z = cz + s * o.X + c * o.Z;
        return new Vector3((float)x, (float)(o.Y + sway), (float)(z + 0.5 * sway));
    }
}
