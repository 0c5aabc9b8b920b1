using System.Globalization;
using System.Numerics;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.NatNet.Protocol;
using static MarkerRepair.NatNet.Repair.WireValues;
using MarkerRepair.NatNet.Transport;
using MarkerRepair.NatNet.Transport.Relay;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Repair;

/// <summary>
/// The live repair: an <see cref="IFrameProcessor"/> for <see cref="NatNetRelay"/> that runs every NatNet
/// frame through a <see cref="RepairSession"/> and writes the result back into the same
/// <see cref="FrameOfData"/>, so clients downstream see what Motive would have sent had it tracked better.
/// <para>
/// Layout: one slot per labeled marker id (<c>model &lt;&lt; 16 | marker</c>) named in the model
/// definitions (marker sets, each set's model id from the rigid body, skeleton or asset of the same name;
/// rigid-body and asset markers), plus <c>spareSlots</c> preallocated slots for ids that arrive without
/// being described. New definitions with a different layout start a new layout and a new session (and
/// call the stage factory again); identical definitions keep the session.
/// </para>
/// <para>
/// Per frame: labeled markers present and not flagged occluded are measurements (positions in metres,
/// the stream's units, Motive axes Y-up); described ids not in the frame, occluded ones and NaN positions
/// are missing; unlabeled markers (model id 0, or the unlabeled bit) go in as anonymous markers. After
/// <see cref="RepairSession.Process"/>:
/// <list type="bullet">
/// <item>a marker judged a good measurement is left exactly as received (same struct, bit for bit);</item>
/// <item>a marker placed by the model (predicted, a rejected jump replaced, rigid body, skeleton) is emitted
/// with its original id, our position, the <see cref="LabeledMarkerParams.Occluded"/> (not measured this frame),
/// <see cref="LabeledMarkerParams.ModelSolved"/> and <see cref="LabeledMarkerParams.HasModel"/> bits (plus
/// <see cref="LabeledMarkerParams.Active"/> when it was an active marker), and as residual the estimate's
/// per-axis standard deviation in metres; a marker hidden upstream reappears this way, after the received
/// ones;</item>
/// <item>a swap undone (a measurement under its right label): point-cloud solved, has model and model solved,
/// not occluded, the received residual;</item>
/// <item>an unlabeled marker given its label back by an identify stage: emitted under the label's id
/// (point-cloud solved, has model) and removed from the unlabeled ones; other unlabeled markers are untouched;</item>
/// <item>a marker the repair cannot estimate stays absent (or, when upstream sent it flagged occluded, as received).</item>
/// </list>
/// Marker-set positions of filled and corrected markers are updated as well; unavailable ones keep what
/// upstream sent (Motive's (0, 0, 0)). The upstream's rigid bodies, skeletons, legacy "other" markers and 4.1
/// asset markers are passed on unchanged.
/// </para>
/// <para>
/// Bodies (with <see cref="NatNetBodyOptions"/>): the session's model is chosen at its start (the given one, else
/// one built from the upstream's definitions, else one learned online; <see cref="ModelSource"/> and
/// <see cref="ModelSummary"/> say which), and with <see cref="NatNetBodyOptions.Rebroadcast"/> its solved segments are
/// appended to every repaired frame as rigid bodies and a skeleton, and described in <see cref="ServedDefinitions"/>
/// (the upstream's definitions followed by ours), which a server given to <see cref="ServeDefinitionsWith"/> answers
/// to NAT_REQUEST_MODELDEF. The first frame after our assets change (a model learned online swaps in, a new
/// session) carries the <see cref="FrameParams.TrackedModelsChanged"/> bit so clients fetch the definitions again.
/// </para>
/// <para>
/// Time: the session's dt comes from the frame numbers and the frame rate (or the timestamps, per
/// <see cref="RepairOptions.TimeSource"/>), so a dropped frame is a longer step. The rate is the one given to
/// the constructor, or else inferred from the first frames' timestamps (frames before it is known are passed
/// on unchanged); streams without timestamps fall back to <see cref="DefaultFrameRateHz"/>.
/// </para>
/// <para>
/// Threading: <see cref="Process"/> runs on one thread at a time (the relay's receive thread) and allocates
/// nothing in steady state (only when the layout changes or a frame larger than any before arrives).
/// The counters may be read from any thread.
/// </para>
/// </summary>
public sealed class NatNetRepairProcessor : IFrameProcessor
{
    /// <summary>Default number of spare slots for labeled ids not named in the model definitions.</summary>
    public const int DefaultSpareSlots = 64;

    /// <summary>Frame rate assumed when the stream has no usable timestamps and none was given, Hz.</summary>
    public const double DefaultFrameRateHz = 120;

    /// <summary>Unlabeled markers one frame can offer the session; more are passed on untouched.</summary>
    internal const int AnonymousCapacity = 512;

    private const int Anonymous = -1;
    private const int Untouched = -2;

    private readonly RepairOptions _options;
    private readonly Func<IReadOnlyList<string>, IReadOnlyList<IFrameStage>>? _stageFactory;
    private readonly double? _fixedRateHz;
    private readonly int _spareSlots;
    private readonly FrameRateEstimator _rateEstimator = new();
    private readonly NatNetBodyOptions? _bodies;
    private readonly BodyBroadcaster? _broadcaster;
    private NatNetServer? _server;
    private ModelDefinitionsMessage? _served;
    private ModelDefinitionsMessage? _servedUpstream;
    private IReadOnlyList<DataDescription>? _servedOurs;
    private ModelDefinitionsMessage? _pushed;
    private int _modelSource;
    private string _modelSummary = "no session yet";
    private long _modelsChangedFrames;
    private int _bodiesLastFrame;

    private ModelDefinitionsMessage? _definitions;
    private MarkerLayout _layout;
    private RepairSession? _session;
    private MarkerFrame? _frame;
    private bool _sessionFailed;
    private double _rateHz = double.NaN;

    private int[] _entryOfSlot = [];
    private float[] _lastSize = [];
    private bool[] _lastActive = [];
    private LabeledMarker[] _input = [];
    private int _inputCount;
    private int[] _inputSlot = [];
    private bool[] _anonymousOffered = [];
    private bool[] _anonymousKept = [];
    private string?[] _setCacheNames = [];
    private int[]?[] _setCacheSlots = [];

    private long _framesProcessed;
    private long _framesPassedThrough;
    private long _markersRepaired;
    private int _markersRepairedLastFrame;
    private int _sessionsStarted;
    private long _markersWithoutSlot;

    /// <summary>Creates the processor; the layout is built from the definitions the first frames come with.</summary>
    /// <param name="options">Repair tunables (validated here).</param>
    /// <param name="stageFactory">Called with the marker labels of each new layout (in slot order, as
    /// <c>Set:Marker</c>; spare slots carry placeholders) to make the stages (rigid bodies, skeleton) of its
    /// session; null: the filter alone.</param>
    /// <param name="frameRateHz">The stream's frame rate, Hz (e.g. the upstream's answer to "FrameRate"); null:
    /// inferred from the frames' timestamps.</param>
    /// <param name="spareSlots">Slots kept for labeled ids that are not in the definitions.</param>
    /// <param name="bodies">Body-model policy and rebroadcast; null: no rebroadcast, and without a stage factory the
    /// filter alone. With a stage factory, only its rebroadcast settings apply (the factory makes the stages).</param>
    public NatNetRepairProcessor(
        RepairOptions options,
        Func<IReadOnlyList<string>, IReadOnlyList<IFrameStage>>? stageFactory = null,
        double? frameRateHz = null,
        int spareSlots = DefaultSpareSlots,
        NatNetBodyOptions? bodies = null)
    {
        ArgumentNullException.ThrowIfNull(options);
        options.Validate();
        if (frameRateHz is { } r && (!(r > 0) || !double.IsFinite(r)))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), r, "the frame rate must be positive and finite (Hz)");
        }
        ArgumentOutOfRangeException.ThrowIfNegative(spareSlots);
        ArgumentOutOfRangeException.ThrowIfGreaterThan(spareSlots, 65_536);
        _options = options;
        _stageFactory = stageFactory;
        _fixedRateHz = frameRateHz;
        _spareSlots = spareSlots;
        _layout = MarkerLayout.Build(null, spareSlots);
        _bodies = bodies;
        _broadcaster = bodies is { Rebroadcast: true } ? new BodyBroadcaster(bodies.SkeletonCoordinates) : null;
    }

    /// <summary>Where the current session's body model comes from (<see cref="NatNetModelSource.None"/> before the first session).</summary>
    public NatNetModelSource ModelSource => (NatNetModelSource)Volatile.Read(ref _modelSource);

    /// <summary>One line saying which model the current session uses and why (English).</summary>
    public string ModelSummary => Volatile.Read(ref _modelSummary);

    /// <summary>The model definitions to serve downstream: the upstream's followed by our rigid bodies and skeleton;
    /// null while we add none (then the upstream's are served as they are). Same thread as <see cref="Process"/>.</summary>
    public ModelDefinitionsMessage? ServedDefinitions => _served;

    /// <summary>Frames given the <see cref="FrameParams.TrackedModelsChanged"/> bit because our assets changed.</summary>
    public long ModelsChangedFrames => Interlocked.Read(ref _modelsChangedFrames);

    /// <summary>Rigid bodies plus skeleton bones added to the last frame.</summary>
    public int BodiesAddedLastFrame => Volatile.Read(ref _bodiesLastFrame);

    /// <summary>
    /// Has <paramref name="server"/> answer NAT_REQUEST_MODELDEF with <see cref="ServedDefinitions"/>: from the next
    /// frame on, whenever the server holds other definitions (the relay sets the upstream's when they arrive), the
    /// processor sets ours again (which makes the server flag the next frames as "tracked models changed").
    /// Thread-safe.
    /// </summary>
    public void ServeDefinitionsWith(NatNetServer server)
    {
        ArgumentNullException.ThrowIfNull(server);
        Volatile.Write(ref _server, server);
    }

    /// <summary>Frames repaired by a session.</summary>
    public long FramesProcessed => Interlocked.Read(ref _framesProcessed);

    /// <summary>Frames passed on unchanged: while the frame rate was being inferred, or after the stage factory failed.</summary>
    public long FramesPassedThrough => Interlocked.Read(ref _framesPassedThrough);

    /// <summary>Markers emitted with a value the upstream did not measure (filled, corrected, relabelled), all frames.</summary>
    public long MarkersRepaired => Interlocked.Read(ref _markersRepaired);

    /// <summary>Markers repaired in the last frame.</summary>
    public int MarkersRepairedLastFrame => Volatile.Read(ref _markersRepairedLastFrame);

    /// <summary>Sessions started (1 after the first frames; one more for every change of layout).</summary>
    public int SessionsStarted => Volatile.Read(ref _sessionsStarted);

    /// <summary>Labeled-marker occurrences passed on unrepaired because every spare slot was taken.</summary>
    public long MarkersWithoutSlot => Interlocked.Read(ref _markersWithoutSlot);

    /// <summary>The frame rate in use, Hz; NaN until known.</summary>
    public double FrameRateHz => Volatile.Read(ref _rateHz);

    /// <summary>The current session (null until the first frame is repaired); for tests and diagnostics, same thread as <see cref="Process"/>.</summary>
    internal RepairSession? Session => _session;

    /// <summary>The provenance the last repaired frame gave slot <paramref name="slot"/>; same thread as <see cref="Process"/>.</summary>
    internal SampleProvenance LastProvenance(int slot) => _frame is { } f ? f.Provenance[slot] : SampleProvenance.Unavailable;

    /// <summary>The current layout; same thread as <see cref="Process"/>.</summary>
    internal MarkerLayout Layout => _layout;

    /// <summary>"repaired N markers last frame, M in all, K frames" for a status line (allocates).</summary>
    public string FormatStatus() => string.Create(CultureInfo.InvariantCulture,
        $"repaired {MarkersRepairedLastFrame} markers last frame, {MarkersRepaired} in all, over {FramesProcessed} frames");

    /// <inheritdoc />
    public void Process(FrameOfData frame, ModelDefinitionsMessage? definitions)
    {
        ArgumentNullException.ThrowIfNull(frame);
        if (!ReferenceEquals(definitions, _definitions))
        {
            OnDefinitions(definitions);
        }
        if (_session is null && !TryStartSession(frame))
        {
            Interlocked.Increment(ref _framesPassedThrough);
            Volatile.Write(ref _markersRepairedLastFrame, 0);
            return;
        }
        Repair(frame);
    }

    private void OnDefinitions(ModelDefinitionsMessage? definitions)
    {
        _definitions = definitions;
        var layout = MarkerLayout.Build(definitions, _spareSlots);
        if (_layout.SameDefinedLayout(layout))
        {
            return;
        }
        _layout = layout;
        _session = null;
        _frame = null;
        _sessionFailed = false;
    }

    private bool TryStartSession(FrameOfData frame)
    {
        if (double.IsNaN(_rateHz))
        {
            if (_fixedRateHz is { } fixedRate)
            {
                Volatile.Write(ref _rateHz, fixedRate);
            }
            else if (_rateEstimator.Observe(frame.FrameNumber, frame.Timestamp, out var inferred))
            {
                Volatile.Write(ref _rateHz, inferred);
            }
            else if (_rateEstimator.GaveUp)
            {
                Volatile.Write(ref _rateHz, DefaultFrameRateHz);
            }
            else
            {
                return false;
            }
        }
        if (_sessionFailed)
        {
            return false;
        }
        var names = _layout.Names;
        RepairSession session;
        try
        {
            var stages = ChooseStages(names);
            session = new RepairSession(names, _rateHz, _options, stages);
        }
        catch
        {
            // Pass frames on unrepaired rather than drop every one; the relay logs this first failure.
            _sessionFailed = true;
            throw;
        }
        var n = names.Count;
        _session = session;
        _frame = session.CreateFrame(AnonymousCapacity);
        _entryOfSlot = new int[n];
        Array.Fill(_entryOfSlot, -1);
        _lastSize = new float[n];
        _lastActive = new bool[n];
        Array.Clear(_setCacheNames);
        Interlocked.Increment(ref _sessionsStarted);
        return true;
    }

    /// <summary>The stages of a new session: the factory's, or by the body policy (given model, definitions, online).</summary>
    private IReadOnlyList<IFrameStage>? ChooseStages(IReadOnlyList<string> names)
    {
        NatNetModelSource source;
        string summary;
        IReadOnlyList<IFrameStage>? stages;
        if (_stageFactory is not null)
        {
            stages = _stageFactory(names);
            source = NatNetModelSource.StageFactory;
            summary = "stages from the stage factory";
        }
        else if (_bodies is null)
        {
            stages = null;
            source = NatNetModelSource.None;
            summary = "the filter alone (no body model)";
        }
        else if (_bodies.Model is { } given)
        {
            stages = RepairStages.ForLayout(names, _rateHz, given);
            source = NatNetModelSource.Given;
            summary = string.Create(CultureInfo.InvariantCulture, $"the given body model ({given.Segments.Count} segments, {given.Joints.Count} joints)");
        }
        else
        {
            var fromDefinitions = _bodies.ModelFromDefinitions ? DefinitionsModelBuilder.Build(_definitions, _layout) : null;
            if (fromDefinitions?.Model is { } model)
            {
                stages = RepairStages.ForLayout(names, _rateHz, model, learnUncovered: _bodies.LearnOnline);
                source = NatNetModelSource.Definitions;
                var uncovered = RepairStages.Uncovered(model, names);
                summary = "a body model built from the upstream's definitions: " + fromDefinitions.Summary
                    + (_bodies.LearnOnline && uncovered >= 3
                        ? string.Create(CultureInfo.InvariantCulture, $"; the {uncovered} markers it leaves out are learned online beside it")
                        : string.Empty);
            }
            else if (_bodies.LearnOnline)
            {
                stages = RepairStages.ForLayout(names, _rateHz, null);
                source = NatNetModelSource.Online;
                summary = "a body model learned online" + (fromDefinitions is null ? "" : " (" + fromDefinitions.Summary + ")");
            }
            else
            {
                stages = null;
                source = NatNetModelSource.None;
                summary = "the filter alone" + (fromDefinitions is null ? "" : " (" + fromDefinitions.Summary + ")");
            }
        }
        Volatile.Write(ref _modelSource, (int)source);
        Volatile.Write(ref _modelSummary, summary);
        _bodies?.Log?.Invoke(NatNetLogLevel.Information, "repairing " + names.Count.ToString(CultureInfo.InvariantCulture) + " marker slots with " + summary);
        return stages;
    }

    /// <summary>Adds our bodies to the frame, flags a change of our assets, and keeps the served definitions current.</summary>
    private void Rebroadcast(FrameOfData frame, RepairSession session, MarkerFrame mf)
    {
        var broadcaster = _broadcaster!;
        var poses = session.BodyPoses;
        if (broadcaster.Sync(poses, _layout, _definitions))
        {
            frame.Params |= FrameParams.TrackedModelsChanged;
            Interlocked.Increment(ref _modelsChangedFrames);
        }
        var before = frame.RigidBodies.Count + frame.SkeletonBones.Count;
        if (poses is not null)
        {
            broadcaster.Write(frame, poses, mf, _layout, _lastSize);
        }
        Volatile.Write(ref _bodiesLastFrame, frame.RigidBodies.Count + frame.SkeletonBones.Count - before);
        PublishDefinitions(broadcaster.Descriptions);
    }

    private void PublishDefinitions(IReadOnlyList<DataDescription> ours)
    {
        if (!ReferenceEquals(ours, _servedOurs) || !ReferenceEquals(_definitions, _servedUpstream))
        {
            _servedOurs = ours;
            _servedUpstream = _definitions;
            if (ours.Count == 0)
            {
                _served = null;
            }
            else
            {
                var upstream = _definitions?.Descriptions ?? [];
                var all = new List<DataDescription>(upstream.Count + ours.Count);
                all.AddRange(upstream);
                all.AddRange(ours);
                _served = new ModelDefinitionsMessage(all);
            }
        }
        var server = Volatile.Read(ref _server);
        if (server is null)
        {
            return;
        }
        var current = server.ModelDefinitions;
        if (_served is not null)
        {
            if (!ReferenceEquals(current, _served))
            {
                server.SetModelDefinitions(_served);
            }
            _pushed = _served;
        }
        else if (_pushed is not null)
        {
            // Our assets are gone (a new session without a model yet): give the server the upstream's back.
            if (ReferenceEquals(current, _pushed))
            {
                server.SetModelDefinitions(_definitions ?? new ModelDefinitionsMessage([]));
            }
            _pushed = null;
        }
    }

    private void Repair(FrameOfData frame)
    {
        var layout = _layout;
        var session = _session!;
        var mf = _frame!;
        var n = layout.SlotCount;
        var labeled = frame.LabeledMarkers;
        var m = labeled.Count;
        EnsureInputCapacity(m);
        labeled.AsSpan().CopyTo(_input);
        _inputCount = m;

        for (var i = 0; i < n; i++)
        {
            mf.SetMissing(i);
        }
        mf.ClearAnonymous();
        mf.FrameNumber = frame.FrameNumber;
        mf.TimestampSeconds = frame.Timestamp;

        var offered = 0;
        long withoutSlot = 0;
        for (var j = 0; j < m; j++)
        {
            ref readonly var lm = ref _input[j];
            _anonymousOffered[j] = false;
            if (IsAnonymous(lm))
            {
                _inputSlot[j] = Anonymous;
                if (IsFinite(lm.Position) && mf.TryAddAnonymous(ToVec3(lm.Position), lm.Id))
                {
                    _anonymousOffered[j] = true;
                    offered++;
                }
                continue;
            }
            if (!layout.TryGetSlot(lm.Id, out var slot) && !layout.TryAssignSpare(lm.Id, out slot))
            {
                _inputSlot[j] = Untouched;
                withoutSlot++;
                continue;
            }
            if (_entryOfSlot[slot] >= 0)
            {
                // The same id twice in one frame: the first one counts, the others pass unchanged.
                _inputSlot[j] = Untouched;
                continue;
            }
            _entryOfSlot[slot] = j;
            _inputSlot[j] = slot;
            _lastSize[slot] = lm.Size;
            _lastActive[slot] = (lm.Params & LabeledMarkerParams.Active) != 0;
            if (!lm.Occluded && IsFinite(lm.Position))
            {
                mf.SetMeasured(slot, ToVec3(lm.Position), lm.Residual);
            }
        }

        session.Process(mf);

        MarkKeptAnonymous(mf, m, offered);
        var repaired = WriteLabeled(labeled, mf, session.Context.Status, m, n);
        WriteMarkerSets(frame, mf);
        if (_broadcaster is not null)
        {
            Rebroadcast(frame, session, mf);
        }

        Interlocked.Increment(ref _framesProcessed);
        Interlocked.Add(ref _markersRepaired, repaired);
        Volatile.Write(ref _markersRepairedLastFrame, repaired);
        if (withoutSlot > 0)
        {
            Interlocked.Add(ref _markersWithoutSlot, withoutSlot);
        }
    }

    /// <summary>Which offered unlabeled markers are still unlabeled after the session (an identify stage removes those it relabels).</summary>
    private void MarkKeptAnonymous(MarkerFrame mf, int m, int offered)
    {
        var all = mf.AnonymousCount == offered;
        for (var j = 0; j < m; j++)
        {
            _anonymousKept[j] = all;
        }
        if (all)
        {
            return;
        }
        var ids = mf.AnonymousIds;
        var positions = mf.AnonymousPositions;
        for (var a = 0; a < ids.Length; a++)
        {
            for (var j = 0; j < m; j++)
            {
                if (_inputSlot[j] == Anonymous && _anonymousOffered[j] && !_anonymousKept[j]
                    && _input[j].Id == ids[a] && ToVec3(_input[j].Position) == positions[a])
                {
                    _anonymousKept[j] = true;
                    break;
                }
            }
        }
    }

    private int WriteLabeled(NatNetArray<LabeledMarker> labeled, MarkerFrame mf, ReadOnlySpan<MeasurementStatus> status, int m, int n)
    {
        var provenance = mf.Provenance;
        var repaired = 0;
        labeled.Clear();
        for (var j = 0; j < m; j++)
        {
            ref readonly var lm = ref _input[j];
            var s = _inputSlot[j];
            if (s == Anonymous)
            {
                if (!_anonymousOffered[j] || _anonymousKept[j])
                {
                    labeled.Add(lm);
                }
                continue;
            }
            if (s == Untouched || provenance[s] is SampleProvenance.Measured or SampleProvenance.Unavailable)
            {
                labeled.Add(lm);
                continue;
            }
            labeled.Add(Emit(s, lm.Id, lm.Size, lm.Params, lm.Residual, mf, status[s]));
            repaired++;
        }
        for (var s = 0; s < n; s++)
        {
            var entry = _entryOfSlot[s];
            if (entry >= 0)
            {
                _entryOfSlot[s] = -1;
                continue;
            }
            if (provenance[s] is SampleProvenance.Unavailable or SampleProvenance.Measured)
            {
                continue;
            }
            var active = _lastActive[s] ? LabeledMarkerParams.Active : LabeledMarkerParams.None;
            labeled.Add(Emit(s, _layout.IdOf(s), _lastSize[s], active, float.NaN, mf, status[s]));
            repaired++;
        }
        return repaired;
    }

    /// <summary>
    /// The labeled marker for slot <paramref name="s"/> whose value did not pass through as measured:
    /// <paramref name="size"/>, <paramref name="received"/> params and <paramref name="receivedResidual"/> are
    /// the upstream's for this frame (or the last seen size and active bit, and NaN, when it sent none).
    /// </summary>
    private LabeledMarker Emit(int s, int id, float size, LabeledMarkerParams received, float receivedResidual, MarkerFrame mf, MeasurementStatus status)
    {
        var position = mf.Positions[s];
        var sd = mf.SdMetres[s];
        var active = received & LabeledMarkerParams.Active;
        var wire = ToVector3(position);
        switch (mf.Provenance[s])
        {
            case SampleProvenance.Relabelled:
                {
                    // A measurement: the unlabeled marker it came from gives size, residual and active bit.
                    var source = FindRemovedAnonymous(position);
                    if (source >= 0)
                    {
                        ref readonly var a = ref _input[source];
                        return new LabeledMarker(id, wire, a.Size, (a.Params & LabeledMarkerParams.Active) | LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, a.Residual);
                    }
                    return new LabeledMarker(id, wire, size, active | LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel, Finite(sd));
                }
            case SampleProvenance.Corrected when status == MeasurementStatus.Swapped:
                {
                    // Measured, under the label our model says is right.
                    var residual = float.IsFinite(receivedResidual) ? receivedResidual : Finite(sd);
                    return new LabeledMarker(id, wire, size, active | LabeledMarkerParams.PointCloudSolved | LabeledMarkerParams.HasModel | LabeledMarkerParams.ModelSolved, residual);
                }
            case SampleProvenance.Smoothed:
                return new LabeledMarker(id, wire, size, (received & ~LabeledMarkerParams.Occluded) | LabeledMarkerParams.ModelSolved | LabeledMarkerParams.HasModel, Finite(sd));
            default:
                // Predicted, a rejected measurement replaced, rigid body, skeleton: not measured this frame.
                return new LabeledMarker(id, wire, size, active | LabeledMarkerParams.Occluded | LabeledMarkerParams.ModelSolved | LabeledMarkerParams.HasModel, Finite(sd));
        }
    }

    private int FindRemovedAnonymous(Vec3 position)
    {
        for (var j = 0; j < _inputCount; j++)
        {
            if (_inputSlot[j] == Anonymous && _anonymousOffered[j] && !_anonymousKept[j] && ToVec3(_input[j].Position) == position)
            {
                return j;
            }
        }
        return -1;
    }

    private void WriteMarkerSets(FrameOfData frame, MarkerFrame mf)
    {
        var sets = frame.MarkerSets;
        if (sets.Count > _setCacheNames.Length)
        {
            var size = Math.Max(sets.Count, _setCacheNames.Length * 2);
            Array.Resize(ref _setCacheNames, size);
            Array.Resize(ref _setCacheSlots, size);
        }
        var provenance = mf.Provenance;
        var positions = mf.Positions;
        for (var k = 0; k < sets.Count; k++)
        {
            var name = sets[k].Name;
            int[]? slots;
            if (ReferenceEquals(_setCacheNames[k], name))
            {
                slots = _setCacheSlots[k];
            }
            else
            {
                slots = _layout.MarkerSetSlots(name);
                _setCacheNames[k] = name;
                _setCacheSlots[k] = slots;
            }
            if (slots is null)
            {
                continue;
            }
            var span = frame.GetMarkerSetMarkers(k);
            var count = Math.Min(span.Length, slots.Length);
            for (var e = 0; e < count; e++)
            {
                var s = slots[e];
                if (s < 0 || provenance[s] is SampleProvenance.Measured or SampleProvenance.Unavailable)
                {
                    continue;
                }
                span[e] = ToVector3(positions[s]);
            }
        }
    }

    private void EnsureInputCapacity(int m)
    {
        if (_input.Length >= m)
        {
            return;
        }
        var size = Math.Max(m, Math.Max(64, _input.Length * 2));
        _input = new LabeledMarker[size];
        _inputSlot = new int[size];
        _anonymousOffered = new bool[size];
        _anonymousKept = new bool[size];
    }

    private static bool IsAnonymous(in LabeledMarker marker) =>
        marker.ModelId == 0 || (marker.Params & LabeledMarkerParams.Unlabeled) != 0;

    private static bool IsFinite(Vector3 p) => float.IsFinite(p.X) && float.IsFinite(p.Y) && float.IsFinite(p.Z);

    private static Vec3 ToVec3(Vector3 p) => new(p.X, p.Y, p.Z);


    private static float Finite(float sd) => float.IsFinite(sd) ? sd : 0f;
}
