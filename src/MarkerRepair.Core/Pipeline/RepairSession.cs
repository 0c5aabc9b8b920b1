using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// Repairs a stream of <see cref="MarkerFrame"/>s of one marker layout, in place, one frame at a time,
/// strictly causally (frame t uses frames up to t). The same session serves live NatNet frames and
/// replayed takes. It owns all per-marker state, preallocated at construction: <see cref="Process"/>
/// allocates nothing in steady state.
/// <para>
/// Each frame runs, in order:
/// <list type="number">
/// <item>time: dt from the frame numbers and the rate (or timestamps); a dropped frame is a longer dt,
/// time going backwards restarts the session;</item>
/// <item>predict: every tracked marker's constant-velocity Kalman filter, equations (4) and (5);</item>
/// <item>identify: <see cref="FrameStagePoint.Identify"/> stages (relabelling);</item>
/// <item>detect: the paper's jump test <c>|x_t - x_{t-1}| &gt; delta</c> together with the innovation gate
/// (squared Mahalanobis distance against a chi-square value); swapped label pairs are exchanged back;
/// runs of rejections that are real fast motion are re-accepted;</item>
/// <item>filter: provisional output: accepted measurements unchanged, predictions for missing or rejected
/// markers, unavailable past <see cref="RepairOptions.MaxGapFrames"/> or <see cref="RepairOptions.MaxSdMetres"/>;</item>
/// <item>rigid-body and skeleton stages (<see cref="FrameStagePoint.RigidBody"/>, <see cref="FrameStagePoint.Skeleton"/>),
/// which may offer estimates and reject mis-tracks;</item>
/// <item>emit: fusion (the stages' offers and the filter's prediction combined by inverse variance, or the more
/// certain one where the filter only echoes the stages), the filter's update with the final accepted
/// measurement and piecewise velocity, equations (6) to (8), provenance, standard deviation and events.</item>
/// </list>
/// </para>
/// Not thread-safe: one session per stream, used from one thread at a time.
/// </summary>
public sealed class RepairSession
{
    private readonly string[] _names;
    private readonly int _n;
    private readonly KalmanSettings _ks;
    private readonly double _r;
    private readonly double _rSd;
    private readonly IFrameStage[] _identifyStages;
    private readonly IFrameStage[] _rigidStages;
    private readonly IFrameStage[] _skeletonStages;
    private readonly ISwapGeometry? _swapGeometry;
    private readonly RepairContext _ctx;
    private readonly JumpRunTracker _runs;
    private readonly PiecewiseVelocitySampler _sampler;
    private readonly AdaptiveAcceleration _acceleration;

    private readonly MarkerKalmanFilter[] _filters;
    private readonly bool[] _predictionValid;
    private readonly bool[] _updatedLast;
    private readonly bool[] _rejectedLast;
    private readonly bool[] _measuredLast;
    private readonly bool[] _seen;
    private readonly long[] _lastMeasuredTick;
    private readonly double[] _lastAcceptedTime;
    private readonly double[] _lastUpdateTime;
    private readonly Vec3[] _anchorPosition;
    private readonly Vec3[] _anchorVelocity;
    private readonly Vec3[] _lastOutput;
    private readonly bool[] _inGap;
    private readonly long[] _gapStartTick;
    private readonly int[] _swapPartner;
    private readonly int[] _newPartner;
    private readonly long[] _swapStartTick;
    private readonly int[] _swapVetoRun;
    private readonly long[] _filterStartTick;
    private readonly int[] _flagged;
    private readonly int[] _inGateJumps;
    private readonly bool[] _restartedFromFill;
    private readonly double[] _runDeviation;
    private readonly bool[] _doubtful;
    private readonly bool[] _holdRun;
    private readonly bool[] _fastRestart; // this frame's restart is on evidence of fast motion (acquittal, reacquisition) of a marker seen last frame
    private readonly double[] _ownD2;
    private readonly double[] _gateExtra;
    private readonly bool[] _reinit;
    private readonly Vec3[] _reinitVelocity;
    private readonly Vec3[] _meanVelocity;
    private readonly double[] _velocityVariance;
    private readonly bool[] _suspicious;
    private readonly bool[] _suspectValid;
    private readonly long[] _suspectTick;
    private readonly double[] _suspectTime;
    private readonly Vec3[] _suspectPosition;
    private readonly Vec3[] _suspectVelocity;
    private readonly bool[] _fedSinceMeasured;
    private readonly double[] _nisMean;
    private readonly double[] _rawPredictedSd;
    private readonly int[] _nisCount;
    private readonly GapErrorCalibration _gapCalibration;

    private bool _started;
    private long _firstFrameNumber;
    private long _lastFrameNumber;
    private double _firstTimestamp;
    private double _lastTimestamp;
    private long _tick;

    /// <summary>Creates a session for a marker layout.</summary>
    /// <param name="markerNames">Labels of the markers, in slot order (every frame passed in has this many slots).</param>
    /// <param name="frameRateHz">The source's nominal frame rate, Hz (positive).</param>
    /// <param name="options">Tunables; validated here.</param>
    /// <param name="stages">Stages to plug in (relabelling, rigid bodies, skeleton), run at their
    /// <see cref="IFrameStage.Point"/> in the order given. Null or empty: the filter alone.</param>
    public RepairSession(IReadOnlyList<string> markerNames, double frameRateHz, RepairOptions options, IReadOnlyList<IFrameStage>? stages = null)
    {
        ArgumentNullException.ThrowIfNull(markerNames);
        ArgumentNullException.ThrowIfNull(options);
        if (!(frameRateHz > 0) || !double.IsFinite(frameRateHz))
        {
            throw new ArgumentOutOfRangeException(nameof(frameRateHz), frameRateHz, "frame rate must be positive and finite");
        }
        options.Validate();
        _names = [.. markerNames];
        _n = _names.Length;
        Options = options;
        FrameRateHz = frameRateHz;
        _ks = options.ToKalmanSettings();
        _r = _ks.MeasurementVariance;
        _rSd = Math.Sqrt(_r);

        var stageList = stages ?? [];
        BodyPoses = StageBodyPoseSource.Find(stageList);
        _identifyStages = StagesAt(stageList, FrameStagePoint.Identify);
        _rigidStages = StagesAt(stageList, FrameStagePoint.RigidBody);
        _skeletonStages = StagesAt(stageList, FrameStagePoint.Skeleton);
        foreach (var stage in stageList)
        {
            if (stage is ISwapGeometry geometry)
            {
                _swapGeometry = geometry;
                break;
            }
        }

        _ctx = new RepairContext(_names, options, frameRateHz, 4 * _n + 16);
        _runs = new JumpRunTracker(_n, options.ReacquireFrames, options.AcceptStepAfterFrames, options.ReacquireToleranceMetres);
        _sampler = _ks.CreateSampler(_n, frameRateHz);
        _acceleration = _ks.CreateAdaptiveAcceleration(_n);

        _filters = new MarkerKalmanFilter[_n];
        _predictionValid = new bool[_n];
        _updatedLast = new bool[_n];
        _rejectedLast = new bool[_n];
        _measuredLast = new bool[_n];
        _seen = new bool[_n];
        _lastMeasuredTick = new long[_n];
        _lastAcceptedTime = new double[_n];
        _lastUpdateTime = new double[_n];
        _anchorPosition = new Vec3[_n];
        _anchorVelocity = new Vec3[_n];
        _lastOutput = new Vec3[_n];
        _inGap = new bool[_n];
        _gapStartTick = new long[_n];
        _swapPartner = new int[_n];
        _newPartner = new int[_n];
        _swapStartTick = new long[_n];
        _swapVetoRun = new int[_n];
        _filterStartTick = new long[_n];
        _flagged = new int[_n];
        _inGateJumps = new int[_n];
        _restartedFromFill = new bool[_n];
        _runDeviation = new double[_n];
        _doubtful = new bool[_n];
        _holdRun = new bool[_n];
        _fastRestart = new bool[_n];
        _ctx.Geometry = _swapGeometry;
        _ctx.Doubtful = _doubtful;
        _ownD2 = new double[_n];
        _gateExtra = new double[_n];
        _reinit = new bool[_n];
        _reinitVelocity = new Vec3[_n];
        _meanVelocity = new Vec3[_n];
        _velocityVariance = new double[_n];
        _suspicious = new bool[_n];
        _suspectValid = new bool[_n];
        _suspectTick = new long[_n];
        _suspectTime = new double[_n];
        _suspectPosition = new Vec3[_n];
        _suspectVelocity = new Vec3[_n];
        _fedSinceMeasured = new bool[_n];
        _nisMean = new double[_n];
        _rawPredictedSd = new double[_n];
        _nisCount = new int[_n];
        _gapCalibration = new GapErrorCalibration(_n);
        ResetState();
    }

    /// <summary>The rigid-body and skeleton poses of the last processed frame, or null when the session runs no rigid-body stage.</summary>
    public IBodyPoseSource? BodyPoses { get; }

    /// <summary>Marker labels, in slot order.</summary>
    public IReadOnlyList<string> MarkerNames => _names;

    /// <summary>Number of labelled markers per frame.</summary>
    public int MarkerCount => _n;

    /// <summary>The nominal frame rate, Hz.</summary>
    public double FrameRateHz { get; }

    /// <summary>The session's options.</summary>
    public RepairOptions Options { get; }

    /// <summary>The per-frame context shared with stages (predictions, verdicts), valid after <see cref="Process"/> until the next call.</summary>
    public RepairContext Context => _ctx;

    /// <summary>The events of the last processed frame (a view of a preallocated buffer, valid until the next call).</summary>
    public ReadOnlySpan<RepairEvent> Events => _ctx.EventBuffer.Events;

    /// <summary>Events that did not fit the per-frame buffer since the session was created (normally 0).</summary>
    public long DroppedEventCount => _ctx.EventBuffer.Dropped;

    /// <summary>Creates a frame sized for this session's layout.</summary>
    public MarkerFrame CreateFrame(int anonymousCapacity = MarkerFrame.DefaultAnonymousCapacity) => new(_n, anonymousCapacity);

    /// <summary>Forgets all per-marker state, as if no frame had been seen (stages are reset too).</summary>
    public void Reset()
    {
        ResetState();
        ResetStages();
    }

    /// <summary>
    /// Repairs <paramref name="frame"/> in place (see the class summary for the stages). On return its
    /// positions, provenance and standard deviations are the repaired output, and <see cref="Events"/> lists
    /// what happened. Allocation-free in steady state.
    /// </summary>
    /// <exception cref="ArgumentException">The frame's marker count differs from the layout's.</exception>
    public void Process(MarkerFrame frame)
    {
        ArgumentNullException.ThrowIfNull(frame);
        if (frame.MarkerCount != _n)
        {
            throw new ArgumentException($"frame has {frame.MarkerCount} marker slots, the session's layout {_n}", nameof(frame));
        }
        var ctx = _ctx;
        ctx.EventBuffer.Clear();
        var dt = AdvanceTime(frame);
        PredictAll(frame, dt);
        ctx.ClearOffers();

        RunStages(_identifyStages, FrameStagePoint.Identify, frame);
        Detect(dt);
        if (_rigidStages.Length + _skeletonStages.Length > 0)
        {
            // What the stages see of this frame before they run (Commit writes every slot again afterwards).
            WriteProvisional(frame);
        }
        RunStages(_rigidStages, FrameStagePoint.RigidBody, frame);
        RunStages(_skeletonStages, FrameStagePoint.Skeleton, frame);
        Commit(frame, dt);
    }

    private static IFrameStage[] StagesAt(IReadOnlyList<IFrameStage> stages, FrameStagePoint point)
    {
        var list = new List<IFrameStage>();
        for (var i = 0; i < stages.Count; i++)
        {
            ArgumentNullException.ThrowIfNull(stages[i], nameof(stages));
            if (stages[i].Point == point)
            {
                list.Add(stages[i]);
            }
        }
        return [.. list];
    }

    private void ResetStages()
    {
        foreach (var s in _identifyStages)
        {
            s.Reset();
        }
        foreach (var s in _rigidStages)
        {
            s.Reset();
        }
        foreach (var s in _skeletonStages)
        {
            s.Reset();
        }
    }

    private void ResetState()
    {
        _started = false;
        _tick = 0;
        Array.Clear(_ctx.TrackedArray);
        Array.Clear(_predictionValid);
        Array.Clear(_updatedLast);
        Array.Clear(_rejectedLast);
        Array.Clear(_measuredLast);
        Array.Clear(_seen);
        Array.Clear(_inGap);
        Array.Fill(_swapPartner, -1);
        Array.Clear(_filterStartTick);
        Array.Clear(_swapVetoRun);
        Array.Fill(_lastOutput, Vec3.Missing);
        Array.Clear(_meanVelocity);
        Array.Clear(_velocityVariance);
        Array.Clear(_suspectValid);
        Array.Clear(_fedSinceMeasured);
        Array.Clear(_restartedFromFill);
        Array.Clear(_nisCount);
        Array.Clear(_nisMean);
        _gapCalibration.ClearAll();
        _runs.ClearAll();
        _sampler.ClearAll();
        _acceleration.ResetAll();
    }

    private double AdvanceTime(MarkerFrame frame)
    {
        var ctx = _ctx;
        double dt = 0;
        long steps = 0;
        if (_started)
        {
            if (Options.TimeSource == RepairTimeSource.FrameNumbers)
            {
                steps = frame.FrameNumber - _lastFrameNumber;
                dt = steps / FrameRateHz;
            }
            else
            {
                dt = frame.TimestampSeconds - _lastTimestamp;
                steps = double.IsFinite(dt) ? Math.Max(1L, (long)Math.Round(dt * FrameRateHz)) : 0;
            }
            if (steps <= 0 || !(dt > 0) || !double.IsFinite(dt))
            {
                // Time went backwards or stood still (a replay looped, a new take): start again.
                ResetState();
                ResetStages();
                ctx.EventBuffer.Add(new RepairEvent(RepairEventKind.Reset, -1, frame.FrameNumber, -1, 0));
                dt = 0;
                steps = 0;
            }
        }
        if (!_started)
        {
            _started = true;
            _firstFrameNumber = frame.FrameNumber;
            _firstTimestamp = frame.TimestampSeconds;
        }
        _tick += steps;
        _lastFrameNumber = frame.FrameNumber;
        _lastTimestamp = frame.TimestampSeconds;
        ctx.FrameNumber = frame.FrameNumber;
        ctx.DtSeconds = dt;
        ctx.TimeSeconds = Options.TimeSource == RepairTimeSource.FrameNumbers
            ? (frame.FrameNumber - _firstFrameNumber) / FrameRateHz
            : frame.TimestampSeconds - _firstTimestamp;
        return dt;
    }

    private void PredictAll(MarkerFrame frame, double dt)
    {
        // Unit-noise steps, scaled per marker by its own sigmaA^2.
        var cv = AxisTransition.ConstantVelocity(dt, 1.0);
        var tau = _ks.CoastTauSeconds;
        var previousTime = _ctx.TimeSeconds - dt;
        var ctx = _ctx;
        var positions = frame.Positions;
        var measured = frame.Measured;
        var maxSd = Options.MaxSdMetres;
        var maxGap = Options.MaxGapFrames;
        for (var i = 0; i < _n; i++)
        {
            var p = positions[i];
            var has = measured[i] && p.IsValid;
            ctx.Raw[i] = has ? p : Vec3.Missing;
            ctx.StatusArray[i] = has ? MeasurementStatus.Accepted : MeasurementStatus.Missing;
            _reinit[i] = false;
            _fastRestart[i] = false;
            ctx.ConfirmedMotion[i] = false;
            _suspicious[i] = false;
            _newPartner[i] = -1;
            _ownD2[i] = double.NaN;
            // In a swap, or (below) failing the jump test: no evidence for the geometry judge this frame.
            _doubtful[i] = _swapPartner[i] >= 0;
            if (ctx.TrackedArray[i])
            {
                ref var f = ref _filters[i];
                // The paper's transition after an update or a rejected measurement (the marker is in view: a
                // spike's prediction must not loosen its own gate); the fading one while it is missing.
                var step = _updatedLast[i] || _rejectedLast[i]
                    ? cv.WithAccelerationVariance(_acceleration.Variance(i))
                    : AxisTransition.Coasting(dt, previousTime - _lastUpdateTime[i], tau, 1.0)
                        .WithAccelerationVariance(_acceleration.Variance(i))
                        .WithVelocityUncertainty(_velocityVariance[i]);
                f.Predict(step, _meanVelocity[i]);
                _gapCalibration.Predict(i, _tick, dt, previousTime, tau, _acceleration.Variance(i));
                var sd = f.PositionSd;
                ctx.PredictedPosition[i] = f.Position;
                ctx.PredictedVelocity[i] = f.Velocity;
                // Calibrated to the errors the filter has shown: its one-step innovations, normalised by the
                // variance it predicted for them, average 1 per axis when Q and R are right; larger, every
                // prediction is that much less certain than its covariance says.
                // Further into a gap, by the errors its multi-step extrapolations have shown at that gap age.
                _rawPredictedSd[i] = sd;
                var scale = InnovationScale(i);
                var ahead = _tick - _lastMeasuredTick[i];
                if (ahead >= 2)
                {
                    scale = Math.Max(scale, _gapCalibration.Scale(i, ahead));
                }
                ctx.PredictedSd[i] = (float)(sd * scale);
                _predictionValid[i] = _tick - _lastMeasuredTick[i] <= maxGap && sd <= maxSd;
            }
            else
            {
                ctx.PredictedPosition[i] = Vec3.Missing;
                ctx.PredictedVelocity[i] = Vec3.Missing;
                ctx.PredictedSd[i] = float.NaN;
                _predictionValid[i] = false;
            }
        }
    }

    private void RunStages(IFrameStage[] stages, FrameStagePoint point, MarkerFrame frame)
    {
        _ctx.Point = point;
        for (var s = 0; s < stages.Length; s++)
        {
            stages[s].Process(frame, _ctx);
        }
    }

    private void Detect(double dt)
    {
        var ctx = _ctx;
        _detectDt = dt;
        var gate = Options.InnovationGateChiSquare;
        var delta = Options.JumpMinDisplacementMetres + Options.JumpExpectedSpeedMetresPerSecond * dt;
        var delta2 = delta * delta;
        var floor = Options.GateFloorSpeedChangeMetresPerSecond * dt;
        var floor2 = floor * floor;
        var speedFraction = Options.GateSpeedFraction;
        var flaggedCount = 0;
        var inGateJumpCount = 0;
        for (var i = 0; i < _n; i++)
        {
            var st = ctx.StatusArray[i];
            if (st == MeasurementStatus.Missing)
            {
                if (_runs.RunLength(i) > 0)
                {
                    ctx.AddEvent(RepairEventKind.JumpEnd, i, -1, _runs.RunLength(i));
                    _runs.Clear(i);
                }
                continue;
            }
            if (!_predictionValid[i])
            {
                _runs.Clear(i);
                continue; // (re)starts the filter
            }
            if (_inGap[i] && _fedSinceMeasured[i])
            {
                // Back from a gap the stages bridged: the prediction only echoes their fill, with a variance that
                // says nothing of its real error, so the filter cannot judge the measurement. It is accepted and
                // the filter restarts on it; the rigid-body stage, which fits the segment's other markers in this
                // frame, still rejects it if it is a mis-track.
                Restart(i, ctx.PredictedVelocity[i]);
                _restartedFromFill[i] = true;
                continue;
            }
            if (_restartedFromFill[i])
            {
                // The second measurement after such a restart: the filter's velocity is still the fill's, which
                // lags a fast limb, so it cannot judge this one either. The track restarts on the two measurements.
                _restartedFromFill[i] = false;
                if (_measuredLast[i] && ctx.TimeSeconds > _lastAcceptedTime[i])
                {
                    Restart(i, VelocitySinceAccepted(i));
                    continue;
                }
            }
            var turn = speedFraction * dt;
            _gateExtra[i] = turn * turn * ctx.PredictedVelocity[i].LengthSquared;
            var d2 = _filters[i].MahalanobisSquared(ctx.Raw[i], _r, _gateExtra[i]);
            _ownD2[i] = d2;
            // The paper's |x_t - x_{t-1}| > delta, and the innovation gate: both must fail to reject.
            // A run of rejections goes on, inside the gate, while the partners' distances back the prediction against
            // the measurement: a constant spike's prediction grows uncertain enough to let it in after a frame or two.
            // (Asked in this loop, the verdict sees this frame's jump flags only for the markers before this one: a
            // partner later in the order that fails its jump test now still counts as evidence.)
            var outside = d2 > gate;
            if (!outside && _swapGeometry is not null && _runs.RunLength(i) == 0
                && (ctx.Raw[i] - ctx.PredictedPosition[i]).LengthSquared > delta2 && BothJudgesBackPrediction(i, gate))
            {
                // Inside a gate that fast motion widened, but off by more than delta, and both geometric judges back the
                // prediction: the distances to the steadiest partners, and the placement from the markers that moved
                // rigidly with it. A spike, which the filter alone would let in (on the tennis serve 30 to 80 mm spikes
                // of hand and trunk markers at 1 to 1.5 m/s went through).
                outside = true;
            }
            var continues = !outside && ContinuesRun(i, floor2);
            var holdRun = !outside && !continues && _runs.RunLength(i) > 0
                && (ctx.GeometryVerdict(i, ctx.PredictedPosition[i]) < 0 || (_swapGeometry is not null && PlacementHoldsRun(i)));
            if (outside || continues || holdRun)
            {
                // Outside the gate: a swap candidate, and a jump if the paper's test and the floor agree.
                _flagged[flaggedCount++] = i;
                _doubtful[i] = true;
                _holdRun[i] = holdRun;
                continue;
            }
            EndRun(i);
            if (_swapGeometry is not null && SeenLastFrame(i) && WouldBeJump(i, delta2, floor2))
            {
                // Inside its gate but far from its prediction and its last output: a partner a flagged marker's
                // swap may have taken (a wide gate after fast motion lets the stolen measurement in). Only a marker
                // seen in the previous frame (accepted or rejected): one back from a gap has a coasted prediction,
                // whose wide gate says nothing, and no track a swap could have taken it from. Only with the
                // geometry to veto them: the filter alone then exchanged spiked markers with fast neighbours.
                _inGateJumps[inGateJumpCount++] = i;
            }
        }

        if (Options.DetectSwaps)
        {
            if (_swapGeometry is not null)
            {
                ContinueSwaps(gate);
            }
            if (flaggedCount + inGateJumpCount >= 2)
            {
                ResolveSwaps(flaggedCount, inGateJumpCount, gate, delta2, floor2);
            }
        }
        ReportSwaps();

        for (var k = 0; k < flaggedCount; k++)
        {
            // Outside the gate but within the floor or delta: accepted below, as good evidence for the geometry as any.
            var i = _flagged[k];
            _doubtful[i] = _newPartner[i] >= 0 || _holdRun[i] || WouldBeJump(i, delta2, floor2);
        }
        for (var k = 0; k < flaggedCount; k++)
        {
            var i = _flagged[k];
            if (_newPartner[i] >= 0)
            {
                continue;
            }
            if (_doubtful[i]) // the jump test, as the loop above found it
            {
                if (_runs.RunLength(i) == 0 && !BackOnEarlierTrack(i, ctx.TimeSeconds, ctx.Raw[i])
                    && AcquittedByGeometry(i))
                {
                    // (A marker back on the track it had before a suspicious acceptance is the late jump's, below.)
                    Acquit(i);
                    continue;
                }
                JudgeRejected(i, floor2);
                continue;
            }
            // Accepted although outside the gate (saved by delta or the floor): remember the track before it,
            // in case it was a small spike and the marker comes back (see JudgeRejected).
            _suspicious[i] = true;
            EndRun(i);
        }
    }

    /// <summary>Inside the gate, but still on the track of a run of rejections (a long spike whose prediction
    /// grew uncertain), and away from the prediction by more than the floor: the run goes on.</summary>
    private bool ContinuesRun(int i, double floor2)
    {
        var ctx = _ctx;
        return _runs.RunLength(i) > 0
            && (ctx.Raw[i] - ctx.PredictedPosition[i]).LengthSquared > floor2
            && _runs.Continues(i, ctx.TimeSeconds, ctx.Raw[i], ctx.PredictedVelocity[i]);
    }

    private void EndRun(int i)
    {
        if (_runs.RunLength(i) > 0)
        {
            _ctx.AddEvent(RepairEventKind.JumpEnd, i, -1, _runs.RunLength(i));
            _runs.Clear(i);
        }
    }

    /// <summary>
    /// Among the markers that failed the jump test, finds pairs whose measurements fit each other's
    /// predictions (both within the gate) better than their own (lower summed squared Mahalanobis distance),
    /// and exchanges their measurements back. A flagged marker's partner may also be one that passed its gate but
    /// moved like a jump (a wide gate after fast motion lets a stolen measurement in); two such markers need
    /// <see cref="RepairOptions.InGateSwapRatio"/> times the better fit. The two measurements must lie about as far
    /// apart as the predictions, and both filters must have run for a frame. The geometry (the distances to each
    /// marker's steadiest partners) can veto an exchange the filters propose, and propose one they cannot see: at
    /// 10 m/s and 50 Hz a marker moves further in a frame than a swap displaces it. Greedy, best partner first;
    /// O(F^2) in the F candidates.
    /// </summary>
    private void ResolveSwaps(int flaggedCount, int inGateJumpCount, double gate, double delta2, double floor2)
    {
        var ctx = _ctx;
        var total = flaggedCount + inGateJumpCount;
        for (var a = 0; a < total; a++)
        {
            var i = a < flaggedCount ? _flagged[a] : _inGateJumps[a - flaggedCount];
            if (_newPartner[i] >= 0 || !WouldBeJump(i, delta2, floor2) || !Settled(i))
            {
                continue;
            }
            var best = -1;
            var geometricBest = -1;
            var bestCost = double.PositiveInfinity;
            for (var b = a + 1; b < total; b++)
            {
                var j = b < flaggedCount ? _flagged[b] : _inGateJumps[b - flaggedCount];
                if (_newPartner[j] >= 0 || !WouldBeJump(j, delta2, floor2) || !Settled(j))
                {
                    continue;
                }
                var dij = _filters[i].MahalanobisSquared(ctx.Raw[j], _r, _gateExtra[i]);
                if (dij > gate || !Distinct(i, j))
                {
                    continue;
                }
                var dji = _filters[j].MahalanobisSquared(ctx.Raw[i], _r, _gateExtra[j]);
                if (dji > gate)
                {
                    continue;
                }
                var cost = dij + dji;
                // Two markers that both passed their gates are exchanged only on much the better fit.
                var margin = a < flaggedCount ? 1.0 : Options.InGateSwapRatio;
                if (cost * margin < _ownD2[i] + _ownD2[j] && cost < bestCost)
                {
                    bestCost = cost;
                    best = j;
                }
                else if (best < 0 && geometricBest < 0 && _swapGeometry is not null && _swapGeometry.Judge(i, j, ctx.Raw, ctx.StatusArray, _doubtful) > 0)
                {
                    geometricBest = j;
                }
            }
            if (best >= 0 && _swapGeometry is not null && _swapGeometry.Judge(i, best, ctx.Raw, ctx.StatusArray, _doubtful) < 0)
            {
                best = -1; // the partners' distances back the source's labels
            }
            best = best >= 0 ? best : geometricBest;
            if (best >= 0)
            {
                Exchange(i, best);
                _swapVetoRun[Math.Min(i, best)] = 0;
            }
        }
    }

    /// <summary>
    /// A swap undone in the previous frame goes on while the exchanged measurements' summed squared Mahalanobis
    /// distances to the two predictions stay below <see cref="RepairOptions.SwapKeepRatio"/> times the source
    /// labels' own, with no gate or jump test: once the filters follow the true tracks, a swap that lasts shows as
    /// an exchange every frame, and in fast motion the jump test and the gate stop telling it apart from motion
    /// (the labels would then be taken over for good). Within it, a glitch on one slot (outside the new marker's
    /// gate, no better than the old fit) is held off and only the other measurement handed over; a merge (both on one
    /// spot) holds both off; with one marker unseen the other's measurement goes to the marker whose label it carries;
    /// with both unseen the swap waits. It ends when the source's own labels fit clearly better, when the one seen no
    /// longer fits its partner, or when the distances to the two markers' steadiest partners (the donor
    /// fill's statistics) back the source's labels for <see cref="RepairOptions.SwapVetoFrames"/> frames in a row:
    /// the filters alone cannot tell a lasting swap from an exchange that should never have started, since after
    /// it they follow whichever tracks they were given. So it runs only beside a stage that knows the geometry
    /// (<see cref="ISwapGeometry"/>, the donor fill); the filter alone judges every frame afresh, as the paper's
    /// detector (on the tennis serve, carrying swaps without the geometry changed 8,300 clean samples instead of 3,400).
    /// </summary>
    private void ContinueSwaps(double gate)
    {
        var ctx = _ctx;
        var keep = Options.SwapKeepRatio;
        var vetoFrames = Options.SwapVetoFrames;
        for (var i = 0; i < _n; i++)
        {
            var j = _swapPartner[i];
            if (j <= i || _swapPartner[j] != i || _newPartner[i] >= 0 || _newPartner[j] >= 0)
            {
                continue;
            }
            var ownI = OwnD2(i);
            var ownJ = OwnD2(j);
            var hasI = double.IsFinite(ownI);
            var hasJ = double.IsFinite(ownJ);
            if (!hasI || !hasJ)
            {
                ContinueWithOne(i, j, hasI ? ownI : ownJ, hasI, hasJ, keep);
                continue;
            }
            var dij = _filters[i].MahalanobisSquared(ctx.Raw[j], _r, _gateExtra[i]);
            var dji = _filters[j].MahalanobisSquared(ctx.Raw[i], _r, _gateExtra[j]);
            if (!(dij + dji < keep * (ownI + ownJ)))
            {
                continue;
            }
            var geometry = _swapGeometry is null ? 0 : _swapGeometry.Judge(i, j, ctx.Raw, ctx.StatusArray, _doubtful);
            if (geometry < 0)
            {
                // The partners' distances back the source's labels: a glitch of one frame does not end the swap, a
                // few frames in a row do.
                if (++_swapVetoRun[i] >= vetoFrames)
                {
                    continue;
                }
            }
            else
            {
                _swapVetoRun[i] = 0;
            }
            if (Merged(i, j))
            {
                // Both measurements on one spot (a merge, a ghost): neither says which marker it is.
                HoldOff(i, j);
                continue;
            }
            // Each exchanged measurement on its own: one outside its new marker's gate that fits it no better than the
            // source's label fits the old (a glitch on one slot) is held off, and only the other is handed over.
            var toI = dij <= gate || dij < keep * ownI;
            var toJ = dji <= gate || dji < keep * ownJ;
            if (toI && toJ)
            {
                Exchange(i, j);
            }
            else if (toJ)
            {
                HandOver(i, j, rejectFrom: true);
            }
            else if (toI)
            {
                HandOver(j, i, rejectFrom: true);
            }
            else
            {
                HoldOff(i, j);
            }
        }
    }

    /// <summary>
    /// A swap where one marker, or both, are not measured (or have no valid prediction) this frame: the one measured
    /// still carries the other's label while it fits the other's prediction within the keep ratio of its own, and
    /// goes to it; with neither measured the swap waits (it is judged again when they are). Otherwise it ends.
    /// </summary>
    private void ContinueWithOne(int i, int j, double own, bool hasI, bool hasJ, double keep)
    {
        var ctx = _ctx;
        if (!hasI && !hasJ)
        {
            if (ctx.StatusArray[i] == MeasurementStatus.Missing && ctx.StatusArray[j] == MeasurementStatus.Missing)
            {
                Keep(i, j);
            }
            return;
        }
        var from = hasI ? i : j;
        var to = hasI ? j : i;
        if (ctx.StatusArray[to] != MeasurementStatus.Missing || !_predictionValid[to])
        {
            return;
        }
        var cross = _filters[to].MahalanobisSquared(ctx.Raw[from], _r, _gateExtra[to]);
        if (cross < keep * own)
        {
            HandOver(from, to, rejectFrom: false);
        }
    }

    /// <summary>The squared Mahalanobis distance of marker <paramref name="i"/>'s measurement to its prediction as the jump
    /// test found it; for a marker back from a gap the stages bridged (which that test leaves to the stages) its distance
    /// to the prediction of the filter they fed; NaN when it is not measured or has no valid prediction.</summary>
    private double OwnD2(int i)
    {
        if (double.IsFinite(_ownD2[i]))
        {
            return _ownD2[i];
        }
        var ctx = _ctx;
        if (ctx.StatusArray[i] == MeasurementStatus.Missing || !_predictionValid[i] || !ctx.Raw[i].IsValid)
        {
            return double.NaN;
        }
        _gateExtra[i] = 0;
        return _filters[i].MahalanobisSquared(ctx.Raw[i], _r, 0);
    }

    /// <summary>Marker <paramref name="from"/>'s measurement goes to <paramref name="to"/> (the source's swap goes on);
    /// <paramref name="from"/> keeps the other slot's measurement as rejected, or is missing.</summary>
    private void HandOver(int from, int to, bool rejectFrom)
    {
        var ctx = _ctx;
        var measurement = ctx.Raw[from];
        ctx.Raw[from] = rejectFrom ? ctx.Raw[to] : Vec3.Missing;
        ctx.Raw[to] = measurement;
        ctx.StatusArray[to] = MeasurementStatus.Swapped;
        ctx.StatusArray[from] = rejectFrom ? MeasurementStatus.Rejected : MeasurementStatus.Missing;
        Keep(from, to);
        _runs.Clear(from);
        _runs.Clear(to);
    }

    /// <summary>The swap of <paramref name="i"/> and <paramref name="j"/> goes on into the next frame.</summary>
    private void Keep(int i, int j)
    {
        _newPartner[i] = j;
        _newPartner[j] = i;
    }

    /// <summary>The swap goes on, and neither measurement is trusted this frame.</summary>
    private void HoldOff(int i, int j)
    {
        Keep(i, j);
        _ctx.StatusArray[i] = MeasurementStatus.Rejected;
        _ctx.StatusArray[j] = MeasurementStatus.Rejected;
    }

    /// <summary>Two measurements on one spot, while the predictions are apart: a merge or a ghost. In a swap that goes on
    /// through fast motion the predictions stray too far for the test of a swap's start (<see cref="Distinct"/>). "Apart"
    /// is the nearer of the predictions' separation and the pair's own mean distance (with the geometry): two markers
    /// held off together coast apart, and at 10 m/s the serve's wrist pair, 100 mm apart and exchanged, were taken for a
    /// merge within three frames, held off until one was lost, and the swap ended 31 frames early.</summary>
    private bool Merged(int i, int j)
    {
        var (measured, predicted) = Separations(i, j);
        if (_swapGeometry is not null)
        {
            var mean = _swapGeometry.MeanDistance(i, j);
            if (double.IsFinite(mean))
            {
                predicted = Math.Min(predicted, mean);
            }
        }
        return measured < 0.25 * predicted;
    }

    /// <summary>A swap exchanges two markers' measurements, so the two lie about as far apart as their predictions;
    /// two measurements on one spot (a ghost, a merge, a glitch on a neighbour) are no swap.</summary>
    private bool Distinct(int i, int j)
    {
        var (measured, predicted) = Separations(i, j);
        return measured >= 0.5 * predicted && measured <= 2.0 * predicted;
    }

    /// <summary>How far apart markers <paramref name="i"/> and <paramref name="j"/> are measured and predicted, metres.</summary>
    private (double Measured, double Predicted) Separations(int i, int j)
    {
        var ctx = _ctx;
        return ((ctx.Raw[i] - ctx.Raw[j]).Length, (ctx.PredictedPosition[i] - ctx.PredictedPosition[j]).Length);
    }

    /// <summary>A filter started (or restarted) in the previous frame has a velocity from its start alone: too new
    /// to say a measurement was taken from it (on the tennis serve, markers back from the take's own glitches were
    /// otherwise exchanged with a neighbour and kept so; a longer wait missed swaps of fast markers).</summary>
    private const long SwapSettleFrames = 2;

    private bool Settled(int i) => _tick - _filterStartTick[i] >= SwapSettleFrames;

    private void Exchange(int i, int j)
    {
        var ctx = _ctx;
        (ctx.Raw[i], ctx.Raw[j]) = (ctx.Raw[j], ctx.Raw[i]);
        ctx.StatusArray[i] = MeasurementStatus.Swapped;
        ctx.StatusArray[j] = MeasurementStatus.Swapped;
        Keep(i, j);
        _runs.Clear(i);
        _runs.Clear(j);
    }

    /// <summary>A swap is only undone for markers whose own measurement fails the jump test too (the paper's
    /// delta and the floor): in fast motion the innovation gate alone flags clean neighbours, and their
    /// measurements then fit each other's loose predictions about as well as their own.</summary>
    private bool WouldBeJump(int i, double delta2, double floor2)
    {
        var z = _ctx.Raw[i];
        var last = _lastOutput[i];
        var moved = !last.IsValid || (z - last).LengthSquared > delta2;
        return moved && (z - _ctx.PredictedPosition[i]).LengthSquared > floor2;
    }

    private void ReportSwaps()
    {
        var ctx = _ctx;
        for (var i = 0; i < _n; i++)
        {
            var old = _swapPartner[i];
            var now = _newPartner[i];
            if (old == now)
            {
                continue;
            }
            if (old >= 0 && i < old && _swapPartner[old] == i)
            {
                ctx.AddEvent(RepairEventKind.SwapEnd, i, old, (int)(_tick - _swapStartTick[i]));
            }
            if (now >= 0 && i < now)
            {
                ctx.AddEvent(RepairEventKind.SwapStart, i, now);
                _swapStartTick[i] = _tick;
            }
        }
        Array.Copy(_newPartner, _swapPartner, _n);
    }

    private void JudgeRejected(int i, double floor2)
    {
        var ctx = _ctx;
        var z = ctx.Raw[i];
        var t = ctx.TimeSeconds;
        if (_runs.RunLength(i) == 0 && BackOnEarlierTrack(i, t, z))
        {
            // The previous, suspicious acceptance was a spike the floor let through: this is the real track.
            ctx.AddEvent(RepairEventKind.LateJump, i, -1, (int)(_tick - _suspectTick[i]));
            ctx.StatusArray[i] = MeasurementStatus.Accepted;
            ctx.ConfirmedMotion[i] = true;
            _reinit[i] = true;
            _reinitVelocity[i] = _suspectVelocity[i];
            _suspectValid[i] = false;
            return;
        }
        var deviation = (z - ctx.PredictedPosition[i]).Length;
        if (_runs.RunLength(i) == 0)
        {
            var afterGap = !_measuredLast[i];
            var anchorVelocity = afterGap ? ctx.PredictedVelocity[i] : _anchorVelocity[i];
            _runs.Start(i, _anchorPosition[i], anchorVelocity, _lastAcceptedTime[i], afterGap, t, z);
            ctx.StatusArray[i] = MeasurementStatus.Rejected;
            ctx.AddEvent(RepairEventKind.Jump, i);
            _runDeviation[i] = deviation;
            return;
        }
        // The measurement left the run's own track by more than the floor (the spike's offset is gone from it).
        var departs = _runs.DepartureSquared(i, t, z, ctx.PredictedVelocity[i]) > floor2;
        if (PlacementBacksMeasurement(i, PlaceAcceptChiSquare, departs ? PlaceAcceptChiSquare : Options.InnovationGateChiSquare))
        {
            // The markers that moved rigidly with it since its last trusted frame place it at the measurement, and the
            // prediction far off: the spike is over. The prediction coasted while the marker was held off, and a limb
            // that accelerated meanwhile has left it, further than the spike was (on the tennis serve RELB, back from
            // a 72 mm spike at 3.5 m/s, was 140 to 700 mm from it and rejected for 7 frames); the distances to the
            // partners alone could not tell. When the measurement has also left the run's track, the prediction need only
            // be outside the placement's 99% region, not the gate: the filter coasted unfed through the spike, and a slow
            // shoulder marker's prediction, 56 mm off after a 9-frame spike, stood only 4.1 to 4.5 sd from the placement
            // (chi-square 16.5 to 20), so the real marker was rejected for two more frames. The filter restarts with the
            // velocity from the last output, which the stages kept with the limb, not the coasting one.
            ctx.AddEvent(RepairEventKind.JumpEnd, i, -1, _runs.RunLength(i));
            ctx.AddEvent(RepairEventKind.JumpAcquitted, i);
            _suspectValid[i] = false;
            ctx.ConfirmedMotion[i] = true;
            _fastRestart[i] = SeenLastFrame(i);
            Restart(i, RestartVelocity(i, z, t));
            return;
        }
        // Two ways a run can end here, both judged by the partners (asked once, only when one of them applies).
        var backNear = deviation < SpikeEndRatio * _runDeviation[i];
        var verdict = departs || backNear ? ctx.GeometryVerdict(i, ctx.PredictedPosition[i]) : 0;
        if (departs && verdict > 0)
        {
            // The measurement left the run's own track by more than the floor, and the partners back it against the
            // prediction: the spike is over and the marker is back where they say, however far the prediction coasted
            // while it was held off. (Not within the floor of the run's track: a spike that happens to keep its
            // partners' distances must not be let in midway.)
            ctx.AddEvent(RepairEventKind.JumpEnd, i, -1, _runs.RunLength(i));
            Acquit(i);
            return;
        }
        if (backNear && verdict >= 0)
        {
            // Back to within half the spike's distance of the prediction, in one frame (the run's own track, which a
            // spike's end breaks, allows about 130 mm a frame at 50 Hz and would keep rejecting the real marker until the
            // step is accepted): the spike is over, unless the partners back the prediction against it.
            ctx.AddEvent(RepairEventKind.JumpEnd, i, -1, _runs.RunLength(i));
            _runs.Clear(i);
            return;
        }
        _runDeviation[i] = deviation;
        var decision = _runs.Add(i, t, z, Math.Sqrt(_acceleration.Variance(i)));
        if (decision == ReacquireDecision.Reject)
        {
            ctx.StatusArray[i] = MeasurementStatus.Rejected;
            return;
        }
        ctx.AddEvent(decision == ReacquireDecision.AcceptStep ? RepairEventKind.StepAccepted : RepairEventKind.Reacquired, i, -1, _runs.RunLength(i));
        ctx.ConfirmedMotion[i] = true;
        _reinit[i] = true;
        _fastRestart[i] = SeenLastFrame(i);
        _reinitVelocity[i] = _runs.RunVelocity(i);
        _runs.Clear(i);
    }

    /// <summary>A run of rejections ends when a measurement lies closer to the prediction than this fraction of the
    /// run's previous one's distance: the spike is over and the marker is back.</summary>
    private const double SpikeEndRatio = 0.5;

    /// <summary>A run ends on the rigid placement when the measurement is within this chi-square (three degrees of
    /// freedom, 99%) of it ...</summary>
    private const double PlaceAcceptChiSquare = 11.34;

    /// <summary>... and its distance from it is under a quarter of the prediction's (the square of 4 here, as the
    /// chi-squares are compared): a relative test that holds whatever the placement's calibrated uncertainty, which
    /// is wide for a marker whose rigid partners are few or close together.</summary>
    private const double PlaceAcceptDistanceRatio2 = 16;

    /// <summary>The velocity a run ended by the rigid placement restarts with, m/s: from the previous output when it
    /// followed the marker better than the coasting prediction did (the stages kept it with the limb), else the mean
    /// since the last accepted measurement, else the prediction's.</summary>
    private Vec3 RestartVelocity(int i, Vec3 z, double t)
    {
        var ctx = _ctx;
        var last = _lastOutput[i];
        if (last.IsValid && _detectDt > 0 && (z - last).LengthSquared <= (z - ctx.PredictedPosition[i]).LengthSquared)
        {
            return (z - last) / _detectDt;
        }
        return t > _lastAcceptedTime[i] ? VelocitySinceAccepted(i) : ctx.PredictedVelocity[i];
    }

    /// <summary>A measurement that failed the jump test is let in when the partners' distances back it against the
    /// prediction, or, when they cannot tell, when the markers that moved rigidly with it since its last trusted frame place
    /// it within the gate of the measurement and the prediction outside it, four times as far. On the tennis serve the
    /// racket arm's RELB at frame 199 (7.5 m/s, just after the take's own glitches there) failed the jump test whenever
    /// RUPA, its neighbour on the upper arm, had just come back from a gap and the distances could not tell; the
    /// placement backs it.</summary>
    private bool AcquittedByGeometry(int i)
    {
        var verdict = _ctx.GeometryVerdict(i, _ctx.PredictedPosition[i]);
        if (verdict != 0)
        {
            return verdict > 0;
        }
        var gate = Options.InnovationGateChiSquare;
        return PlacementBacksMeasurement(i, gate, gate);
    }

    /// <summary>Marker <paramref name="i"/>'s partners' distances back its prediction against its measurement
    /// (<see cref="RepairContext.GeometryVerdict"/>), and the markers that moved rigidly with it place it outside the
    /// gate from the measurement and four times nearer the prediction.</summary>
    private bool BothJudgesBackPrediction(int i, double gate) =>
        _ctx.GeometryVerdict(i, _ctx.PredictedPosition[i]) < 0
        && _ctx.GeometryPlace(i, _ctx.PredictedPosition[i], out var measured, out var predicted)
        && measured > gate && predicted * PlaceAcceptDistanceRatio2 < measured;

    /// <summary>During a run of rejections, inside the gate: the markers that moved rigidly with marker <paramref name="i"/>
    /// since its last trusted frame place it outside the gate from its measurement, and nearer its prediction than its
    /// measurement. The spike goes on: the prediction's uncertainty grew while it coasted, enough to let the spike in
    /// (on the tennis serve a 36 mm spike of the slow `RTHI` was inside the gate on its third frame, its placement
    /// 55 against the prediction's 6, while the partners' distances could not tell).</summary>
    private bool PlacementHoldsRun(int i) =>
        _ctx.GeometryPlace(i, _ctx.PredictedPosition[i], out var measured, out var predicted)
        && measured > Options.InnovationGateChiSquare && measured > predicted;

    /// <summary>The markers that moved rigidly with marker <paramref name="i"/> since its last trusted frame place it
    /// at its measurement (within <paramref name="measuredBound"/>), and its prediction far off (outside
    /// <paramref name="predictedBound"/>, and four times as far). False without a geometry.</summary>
    private bool PlacementBacksMeasurement(int i, double measuredBound, double predictedBound) =>
        _ctx.GeometryPlace(i, _ctx.PredictedPosition[i], out var measured, out var predicted)
        && measured <= measuredBound && predicted > predictedBound
        && measured * PlaceAcceptDistanceRatio2 < predicted;

    /// <summary>Marker <paramref name="i"/> was measured (accepted or rejected) in the previous frame: during
    /// <see cref="Detect"/>, before <see cref="Commit"/> updates the flags.</summary>
    private bool SeenLastFrame(int i) => _measuredLast[i] || _rejectedLast[i];

    /// <summary>The frame's time step as <see cref="Detect"/> got it, seconds.</summary>
    private double _detectDt;

    /// <summary>Accepts a measurement the jump test failed but the geometry backs: the filter restarts on it, with
    /// the velocity from the last accepted measurement (or the prediction's, after a gap).</summary>
    private void Acquit(int i)
    {
        var ctx = _ctx;
        ctx.AddEvent(RepairEventKind.JumpAcquitted, i);
        _suspectValid[i] = false;
        ctx.ConfirmedMotion[i] = true;
        _fastRestart[i] = SeenLastFrame(i);
        Restart(i, _measuredLast[i] && ctx.TimeSeconds > _lastAcceptedTime[i] ? VelocitySinceAccepted(i) : ctx.PredictedVelocity[i]);
    }

    /// <summary>The filter restarts on this frame's measurement with <paramref name="velocity"/> (m/s); any run ends.</summary>
    private void Restart(int i, Vec3 velocity)
    {
        _runs.Clear(i);
        _reinit[i] = true;
        _reinitVelocity[i] = velocity;
    }

    /// <summary>From the last accepted state to this frame's measurement, m/s (the caller checks that time has passed).</summary>
    private Vec3 VelocitySinceAccepted(int i) =>
        (_ctx.Raw[i] - _anchorPosition[i]) / (_ctx.TimeSeconds - _lastAcceptedTime[i]);

    /// <summary>
    /// True when a rejected measurement lies on the extrapolation of the track held before a recent suspicious
    /// acceptance (within the reacquire tolerance plus three sigmaA of the marker's acceleration over the time).
    /// </summary>
    private bool BackOnEarlierTrack(int i, double t, Vec3 z)
    {
        if (!_suspectValid[i])
        {
            return false;
        }
        if (_tick - _suspectTick[i] > Options.AcceptStepAfterFrames)
        {
            _suspectValid[i] = false;
            return false;
        }
        var span = t - _suspectTime[i];
        var expected = _suspectPosition[i] + _suspectVelocity[i] * span;
        var allowed = Options.ReacquireToleranceMetres + 1.5 * Math.Sqrt(_acceleration.Variance(i)) * span * span;
        return (z - expected).LengthSquared <= allowed * allowed;
    }

    private void WriteProvisional(MarkerFrame frame)
    {
        var ctx = _ctx;
        var positions = frame.Positions;
        var provenance = frame.Provenance;
        var sds = frame.SdMetres;
        var measurementSd = (float)_rSd;
        for (var i = 0; i < _n; i++)
        {
            switch (ctx.StatusArray[i])
            {
                case MeasurementStatus.Accepted:
                    positions[i] = ctx.Raw[i];
                    provenance[i] = SampleProvenance.Measured;
                    sds[i] = measurementSd;
                    break;
                case MeasurementStatus.Relabelled:
                    positions[i] = ctx.Raw[i];
                    provenance[i] = SampleProvenance.Relabelled;
                    sds[i] = measurementSd;
                    break;
                case MeasurementStatus.Swapped:
                    positions[i] = ctx.Raw[i];
                    provenance[i] = SampleProvenance.Corrected;
                    sds[i] = measurementSd;
                    break;
                default:
                    if (_predictionValid[i])
                    {
                        positions[i] = ctx.PredictedPosition[i];
                        provenance[i] = ctx.StatusArray[i] == MeasurementStatus.Rejected ? SampleProvenance.Corrected : SampleProvenance.Predicted;
                        sds[i] = ctx.PredictedSd[i];
                    }
                    else
                    {
                        positions[i] = Vec3.Missing;
                        provenance[i] = SampleProvenance.Unavailable;
                        sds[i] = float.NaN;
                    }
                    break;
            }
        }
    }

    private void Commit(MarkerFrame frame, double dt)
    {
        var ctx = _ctx;
        var positions = frame.Positions;
        var provenance = frame.Provenance;
        var sds = frame.SdMetres;
        var t = ctx.TimeSeconds;
        var maxSd = Options.MaxSdMetres;
        var meanWeight = _ks.MeanVelocityWeight(dt);
        var spreadWeight = KalmanSettings.VelocitySpreadWeight(dt);
        var releaseWeight = _acceleration.ReleaseWeight(dt);
        var measurementSd = (float)_rSd;
        _gapCalibration.BeginFrame();
        for (var i = 0; i < _n; i++)
        {
            var st = ctx.StatusArray[i];
            ref var f = ref _filters[i];
            _rejectedLast[i] = st == MeasurementStatus.Rejected;
            if (st is MeasurementStatus.Accepted or MeasurementStatus.Relabelled or MeasurementStatus.Swapped)
            {
                var z = ctx.Raw[i];
                _gapCalibration.Observe(i, _tick, z, _r);
                if (_reinit[i] || !ctx.TrackedArray[i] || !_predictionValid[i])
                {
                    var v = _reinit[i] ? _reinitVelocity[i] : Vec3.Zero;
                    f.Initialize(z, v, _r, 0, _ks.InitialVelocityVariance);
                    _filterStartTick[i] = _tick;
                    _sampler.Clear(i);
                    if (_reinit[i] && _fastRestart[i] && ctx.TrackedArray[i] && _predictionValid[i])
                    {
                        // Restarted because a marker seen in the previous frame was found to move fast (acquitted, a run
                        // ended by its rigid placement, or a run accepted as motion): it keeps the accelerations it has
                        // shown. Reset to the initial 10 m/s^2, the tennis serve's racket wrist, back at 10 m/s on an arc
                        // of 330 m/s^2, failed the jump test on its next frame.
                        _acceleration.ResetAtLeast(i);
                    }
                    else
                    {
                        _acceleration.Reset(i);
                    }
                    if (!_reinit[i])
                    {
                        _suspectValid[i] = false;
                    }
                }
                else
                {
                    if (_suspicious[i] && (!_suspectValid[i] || _tick - _suspectTick[i] > Options.AcceptStepAfterFrames))
                    {
                        _suspectValid[i] = true;
                        _suspectTick[i] = _tick;
                        _suspectTime[i] = _lastAcceptedTime[i];
                        _suspectPosition[i] = _anchorPosition[i];
                        _suspectVelocity[i] = _anchorVelocity[i];
                    }
                    if (_updatedLast[i] && !_fedSinceMeasured[i] && ctx.PredictedPosition[i].IsValid)
                    {
                        ObserveInnovation(i, z);
                    }
                    if (_sampler.TryGetAcceleration(i, t, z, out var acc, out var spans))
                    {
                        _acceleration.Observe(i, acc, spans, releaseWeight);
                    }
                    if (_sampler.TryGetVelocity(i, t, z, out var zv, out var span))
                    {
                        _ks.VelocityNoise(span, _acceleration.Variance(i), out var rpv, out var rvv);
                        f.UpdatePositionAndVelocity(z, zv, _r, rpv, rvv);
                    }
                    else
                    {
                        f.UpdatePosition(z, _r);
                    }
                }
                _sampler.Push(i, t, z);
                _fedSinceMeasured[i] = false;
                _meanVelocity[i] += (f.Velocity - _meanVelocity[i]) * meanWeight;
                _velocityVariance[i] += ((f.Velocity - _meanVelocity[i]).LengthSquared * (1.0 / 3.0) - _velocityVariance[i]) * spreadWeight;
                ctx.TrackedArray[i] = true;
                _seen[i] = true;
                _updatedLast[i] = true;
                _measuredLast[i] = true;
                _lastMeasuredTick[i] = _tick;
                _lastAcceptedTime[i] = t;
                _lastUpdateTime[i] = t;
                _anchorPosition[i] = f.Position;
                _anchorVelocity[i] = f.Velocity;
                if (_gapCalibration.Due(i, _tick) && _gapCalibration.TakeTurn(i))
                {
                    _gapCalibration.Restart(i, _tick, t, f, _meanVelocity[i], _velocityVariance[i]);
                }
                if (Options.SmoothMeasured)
                {
                    positions[i] = f.Position;
                    provenance[i] = SampleProvenance.Smoothed;
                    sds[i] = (float)f.PositionSd;
                }
                else
                {
                    // Rewritten in case a stage touched the slot: a good measurement leaves bit for bit.
                    positions[i] = z;
                    provenance[i] = st switch
                    {
                        MeasurementStatus.Relabelled => SampleProvenance.Relabelled,
                        MeasurementStatus.Swapped => SampleProvenance.Corrected,
                        _ => SampleProvenance.Measured,
                    };
                    sds[i] = measurementSd;
                }
            }
            else
            {
                CommitEstimate(i, st, frame, maxSd);
            }

            if (st != MeasurementStatus.Missing)
            {
                if (_inGap[i])
                {
                    ctx.AddEvent(RepairEventKind.GapEnd, i, -1, (int)(_tick - _gapStartTick[i]));
                    _inGap[i] = false;
                }
            }
            else if (!_inGap[i] && _seen[i])
            {
                _inGap[i] = true;
                _gapStartTick[i] = _tick;
                ctx.AddEvent(RepairEventKind.GapStart, i);
            }
            _lastOutput[i] = positions[i];
        }
    }

    /// <summary>Samples remembered by the innovation calibration (exponentially weighted).</summary>
    private const int InnovationMemory = 64;

    /// <summary>1 / count for the running means (no division per observation).</summary>
    private static readonly double[] InverseCount = InverseCounts.Table(InnovationMemory);

    private void ObserveInnovation(int i, Vec3 z)
    {
        var predictedVariance = 3.0 * (_rawPredictedSd[i] * _rawPredictedSd[i] + _r);
        var nis = (z - _ctx.PredictedPosition[i]).LengthSquared / predictedVariance;
        var count = _nisCount[i] < InnovationMemory ? ++_nisCount[i] : InnovationMemory;
        _nisMean[i] += (nis - _nisMean[i]) * InverseCount[count];
    }

    /// <summary>The factor (at least 1) by which marker <paramref name="i"/>'s predictions have erred beyond their
    /// covariance: the square root of its mean normalised innovation squared per axis.</summary>
    private double InnovationScale(int i) => _nisCount[i] == 0 ? 1.0 : Math.Sqrt(Math.Max(1.0, _nisMean[i]));

    private void CommitEstimate(int i, MeasurementStatus st, MarkerFrame frame, double maxSd)
    {
        var ctx = _ctx;
        ref var f = ref _filters[i];
        _measuredLast[i] = false;
        // A filter fed with stage estimates since its last real measurement only echoes them, with a variance
        // that no longer says how far it is from a real measurement: it must not outrank the stages that fed
        // it (it would win on its too-small SD and then coast away from them). It is only the fallback for
        // frames where no stage offers.
        var offerSd = ctx.OfferSd[i];
        // A rejected measurement of a marker whose segment is fitted: the rigid fit to the segment's other
        // markers in this frame beats the filter's extrapolation, whose SD (a constant-velocity model) does not
        // grow with the accelerations it misses while the marker is held off.
        var rigidForRejected = st == MeasurementStatus.Rejected && ctx.OfferFromFullFit[i] && !float.IsNaN(offerSd);
        var bestSd = _predictionValid[i] && !_fedSinceMeasured[i] && !rigidForRejected ? ctx.PredictedSd[i] : double.PositiveInfinity;
        var useOffer = !float.IsNaN(offerSd) && offerSd < bestSd && offerSd <= maxSd
            && (st != MeasurementStatus.Rejected || rigidForRejected || !double.IsFinite(bestSd));
        if (useOffer)
        {
            var pos = ctx.OfferPosition[i];
            if (double.IsFinite(bestSd) && st == MeasurementStatus.Missing && _tick - _lastMeasuredTick[i] <= GapErrorCalibration.CycleFrames)
            {
                // A gap the filter still judges on its own, no older than its gap calibration reaches (beyond that its
                // SD has not been checked against real extrapolation errors): its extrapolation and the stages'
                // estimate, combined.
                pos = RepairContext.Combine(ctx.PredictedPosition[i], bestSd, pos, offerSd, out var combinedSd);
                offerSd = (float)combinedSd;
            }
            frame.Positions[i] = pos;
            frame.Provenance[i] = ctx.OfferSource[i];
            frame.SdMetres[i] = offerSd;
            if (Options.FeedStageEstimatesToFilter)
            {
                var variance = Math.Max((double)offerSd * offerSd, 1e-12);
                if (ctx.TrackedArray[i])
                {
                    f.UpdatePosition(pos, variance);
                }
                else
                {
                    f.Initialize(pos, Vec3.Zero, variance, 0, _ks.InitialVelocityVariance);
                    _filterStartTick[i] = _tick;
                    _acceleration.Reset(i);
                    ctx.TrackedArray[i] = true;
                    _seen[i] = true;
                    _sampler.Clear(i);
                }
                _updatedLast[i] = true;
                _lastUpdateTime[i] = ctx.TimeSeconds;
                _fedSinceMeasured[i] = true;
            }
            else
            {
                _updatedLast[i] = false;
            }
            return;
        }

        _updatedLast[i] = false;
        if (st == MeasurementStatus.Rejected && double.IsFinite(bestSd) && !float.IsNaN(offerSd) && offerSd <= maxSd)
        {
            // A rejected measurement with both the filter's extrapolation and a stage's estimate that is not
            // trusted outright: their inverse-variance combination (independent errors), the filter left unfed.
            frame.Positions[i] = RepairContext.Combine(ctx.PredictedPosition[i], bestSd, ctx.OfferPosition[i], offerSd, out var combinedSd);
            frame.Provenance[i] = SampleProvenance.Corrected;
            frame.SdMetres[i] = (float)combinedSd;
            return;
        }
        if (_predictionValid[i])
        {
            frame.Positions[i] = ctx.PredictedPosition[i];
            frame.Provenance[i] = st == MeasurementStatus.Rejected ? SampleProvenance.Corrected : SampleProvenance.Predicted;
            frame.SdMetres[i] = ctx.PredictedSd[i];
            return;
        }

        frame.Positions[i] = Vec3.Missing;
        frame.Provenance[i] = SampleProvenance.Unavailable;
        frame.SdMetres[i] = float.NaN;
        if (ctx.TrackedArray[i])
        {
            // Past the horizon: stop guessing.
            ctx.TrackedArray[i] = false;
            _runs.Clear(i);
            _sampler.Clear(i);
            ctx.AddEvent(RepairEventKind.HorizonExceeded, i, -1, (int)(_tick - _lastMeasuredTick[i]));
        }
    }
}
