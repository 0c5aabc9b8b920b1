using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// Repairs a whole <see cref="Take"/> (what the <c>repair</c> and <c>evaluate</c> verbs call).
/// <list type="bullet">
/// <item><see cref="RepairMode.Realtime"/>: replays the take frame by frame through one
/// <see cref="RepairSession"/>, exactly as a live stream would run: strictly causal, the output of frame t
/// depends only on frames up to t (repairing the first k frames gives the first k frames of the whole).</item>
/// <item><see cref="RepairMode.Offline"/>: <b>currently the realtime pass plus Rauch-Tung-Striebel gap
/// filling</b>, until rigid bodies land: the realtime pass decides which measurements are good (jumps,
/// swaps); runs of rejections that turned out to be real motion get their measurements back; then each
/// marker's accepted measurements are smoothed forward and backward (<see cref="RtsGapSmoother"/>), and every
/// gap and rejected sample takes the smoother's estimate when it is more certain than the realtime one.
/// Measured clean samples still pass through unchanged (unless <see cref="RepairOptions.SmoothMeasured"/>).</item>
/// </list>
/// With rigid-body stages (and <see cref="RepairOptions.RecordBodies"/>, the default) the poses they solve are
/// appended to the output's <see cref="Take.RigidBodies"/> after the input's own tracks (which are kept as
/// they are): per segment a rigid body named after it (the fit of its own markers, missing where not tracked,
/// with the mean marker error) and a bone <c>MarkerRepair:segment</c> (the skeleton pose, tracked or placed,
/// origin at the joint with its parent; Parent names the parent's bone); see <see cref="RepairResult.Segments"/>.
/// Realtime tracks are causal like the markers. Offline, they are those of the forward pass (the whole-take
/// model, seeing frames up to t), not re-solved from the blended and smoothed markers.
/// Motive CSV output holds them; C3D and TRC output ignore them.
/// Thread-safe in the sense that calls share nothing; the input take is only read, unless the caller lets the
/// repair consume it (see <c>consumeInput</c>).
/// </summary>
public static class TakeRepairer
{
    /// <summary>Velocity fade time constant of the offline smoother, seconds (the realtime one is an option).</summary>
    internal const double SmootherFadeSeconds = 1.0;

    /// <summary>Time constant of the mean velocity the offline smoother's velocity fades to, seconds.</summary>
    internal const double SmootherMeanVelocitySeconds = 1.0;

    /// <summary>Repairs <paramref name="input"/> in the mode of <paramref name="options"/>.</summary>
    /// <param name="input">The take (positions in metres; not modified, unless <paramref name="consumeInput"/> in realtime mode).</param>
    /// <param name="options">Tunables and <see cref="RepairOptions.Mode"/>.</param>
    /// <param name="progress">Receives the fraction done, 0 to 1, about a hundred times (on the calling thread).</param>
    /// <param name="stageFactory">Builds the stages (rigid bodies, skeleton) for this take's session; null for the filter alone.
    /// Offline mode may use the whole take to calibrate them; realtime stages must only learn causally.</param>
    /// <param name="consumeInput">Realtime only (offline needs the input whole and ignores it): repair
    /// <paramref name="input"/> in place, so that the output is the input take, changed, and no copy of the take is
    /// made (a one-hour 41-marker take's copy is half a gigabyte; <c>markerrepair bench replay</c>). For callers that do
    /// not need the input afterwards; the output is the same either way.</param>
    public static RepairResult Repair(
        Take input,
        RepairOptions options,
        IProgress<double>? progress = null,
        Func<Take, IReadOnlyList<IFrameStage>>? stageFactory = null,
        bool consumeInput = false)
    {
        ArgumentNullException.ThrowIfNull(input);
        ArgumentNullException.ThrowIfNull(options);
        options.Validate();
        var offline = options.Mode == RepairMode.Offline;
        // Offline smooths measured samples itself (from the raw measurements), so the pass runs unsmoothed.
        var passOptions = offline && options.SmoothMeasured ? options with { SmoothMeasured = false } : options;
        var stages = stageFactory?.Invoke(input);
        var session = new RepairSession(input.MarkerNames, input.FrameRateHz, passOptions, stages);

        var n = input.MarkerCount;
        var frames = input.FrameCount;
        // In place, each sample is read (frame t's input) before it is written (frame t's output), and what the counts
        // need of the input, whether each sample was measured, is kept aside.
        var inPlace = consumeInput && !offline;
        var output = inPlace ? input : input.Clone();
        var inputValid = inPlace ? new bool[input.Positions.Length] : null;
        // Before the output's are made: in place they are the input's own, and a take without residuals gets them here.
        var inputResiduals = input.Residuals;
        var positions = output.Positions;
        var provenance = output.EnsureProvenance();
        var residuals = output.EnsureResiduals();
        var events = new List<RepairEvent>();
        var accepted = offline ? new bool[positions.Length] : null;
        var realtimeSd = offline ? new float[positions.Length] : null;
        var frame = session.CreateFrame(0);
        var reportEvery = Math.Max(1, frames / 100);
        var passShare = offline ? 0.7 : 1.0;
        var bodies = options.RecordBodies && session.BodyPoses is not null ? new BodyTrackRecorder(frames, input.RigidBodies) : null;

        for (var f = 0; f < frames; f++)
        {
            frame.FrameNumber = input.FirstFrame + (long)f;
            frame.TimestampSeconds = f / input.FrameRateHz;
            frame.ClearAnonymous();
            var baseIndex = f * n;
            for (var m = 0; m < n; m++)
            {
                var p = input.Positions[baseIndex + m];
                if (p.IsValid)
                {
                    frame.SetMeasured(m, p, inputResiduals is null ? float.NaN : inputResiduals[baseIndex + m]);
                }
                else
                {
                    frame.SetMissing(m);
                }
                if (inputValid is not null)
                {
                    inputValid[baseIndex + m] = p.IsValid;
                }
            }

            session.Process(frame);
            bodies?.Record(session.BodyPoses!, f);

            var status = session.Context.Status;
            for (var m = 0; m < n; m++)
            {
                var idx = baseIndex + m;
                var prov = frame.Provenance[m];
                positions[idx] = frame.Positions[m];
                provenance[idx] = prov;
                residuals[idx] = prov switch
                {
                    SampleProvenance.Measured => inputResiduals is null ? float.NaN : inputResiduals[idx],
                    SampleProvenance.Unavailable => float.NaN,
                    _ => frame.SdMetres[m],
                };
                if (accepted is not null)
                {
                    accepted[idx] = status[m] is MeasurementStatus.Accepted or MeasurementStatus.Relabelled or MeasurementStatus.Swapped;
                    realtimeSd![idx] = frame.SdMetres[m];
                }
            }
            foreach (var e in session.Events)
            {
                events.Add(e);
            }
            if (progress is not null && (f % reportEvery == 0))
            {
                progress.Report(passShare * f / Math.Max(1, frames));
            }
        }

        if (offline)
        {
            RestoreReacquiredRuns(input, output, accepted!, events);
            RejectLateJumps(input, output, accepted!, realtimeSd!, events);
            if (stageFactory is not null)
            {
                BlendBackwardPass(input, output, accepted!, realtimeSd!, passOptions, stageFactory);
            }
            FillFromSmoother(input, output, accepted!, realtimeSd!, options, progress, passShare);
            FillFromPca(input, output, accepted!, options);
        }
        var segments = bodies?.Finish(output);
        progress?.Report(1.0);
        return new RepairResult(output, options.Mode, Count(input, output, inputValid), events, session.DroppedEventCount, segments, bodies?.ModelVersions ?? 0);
    }

    /// <summary>A rejected run later accepted as real motion was real: give its samples their measurements back.</summary>
    private static void RestoreReacquiredRuns(Take input, Take output, bool[] accepted, List<RepairEvent> events)
    {
        var n = input.MarkerCount;
        var provenance = output.Provenance!;
        var residuals = output.Residuals!;
        foreach (var e in events)
        {
            if (e.Kind != RepairEventKind.Reacquired || e.Marker < 0)
            {
                continue;
            }
            var last = (int)(e.FrameNumber - input.FirstFrame);
            for (var f = Math.Max(0, last - e.Frames + 1); f < last; f++)
            {
                var idx = f * n + e.Marker;
                var p = input.Positions[idx];
                if (!p.IsValid || provenance[idx] != SampleProvenance.Corrected || accepted[idx])
                {
                    continue;
                }
                output.Positions[idx] = p;
                provenance[idx] = SampleProvenance.Measured;
                residuals[idx] = input.Residuals is null ? float.NaN : input.Residuals[idx];
                accepted[idx] = true;
            }
        }
    }

    /// <summary>A jump recognised late passed through in realtime: offline treats its samples as rejected.</summary>
    private static void RejectLateJumps(Take input, Take output, bool[] accepted, float[] realtimeSd, List<RepairEvent> events)
    {
        var n = input.MarkerCount;
        var provenance = output.Provenance!;
        foreach (var e in events)
        {
            if (e.Kind != RepairEventKind.LateJump || e.Marker < 0)
            {
                continue;
            }
            var now = (int)(e.FrameNumber - input.FirstFrame);
            for (var f = Math.Max(0, now - e.Frames); f < now; f++)
            {
                var idx = f * n + e.Marker;
                if (accepted[idx] && provenance[idx] == SampleProvenance.Measured)
                {
                    // No realtime estimate: the smoother's replaces it, or the measurement stays.
                    accepted[idx] = false;
                    realtimeSd[idx] = float.PositiveInfinity;
                }
            }
        }
    }

    /// <summary>
    /// Offline with stages: the same realtime pass over the time-reversed take (the stages built for it), so
    /// every gap is also bridged from its far side; each sample the forward pass did not accept takes the
    /// inverse-variance blend of the two passes' estimates (their standard deviations grow with the time from
    /// their own side, so the blend slides from the forward fill to the backward one across the gap).
    /// </summary>
    private static void BlendBackwardPass(Take input, Take output, bool[] accepted, float[] realtimeSd, RepairOptions passOptions, Func<Take, IReadOnlyList<IFrameStage>> stageFactory)
    {
        var n = input.MarkerCount;
        var frames = input.FrameCount;
        var reversed = new Take(input.FrameRateHz, input.FirstFrame, input.MarkerNames, frames);
        for (var f = 0; f < frames; f++)
        {
            Array.Copy(input.Positions, (frames - 1 - f) * n, reversed.Positions, f * n, n);
        }
        if (input.Residuals is { } inRes)
        {
            var res = reversed.EnsureResiduals();
            for (var f = 0; f < frames; f++)
            {
                Array.Copy(inRes, (frames - 1 - f) * n, res, f * n, n);
            }
        }
        var session = new RepairSession(input.MarkerNames, input.FrameRateHz, passOptions, stageFactory(reversed));
        var frame = session.CreateFrame(0);
        var positions = output.Positions;
        var provenance = output.Provenance!;
        var residuals = output.Residuals!;
        for (var f = 0; f < frames; f++)
        {
            frame.FrameNumber = input.FirstFrame + (long)f;
            frame.TimestampSeconds = f / input.FrameRateHz;
            frame.ClearAnonymous();
            var baseIndex = f * n;
            for (var m = 0; m < n; m++)
            {
                var p = reversed.Positions[baseIndex + m];
                if (p.IsValid)
                {
                    frame.SetMeasured(m, p, reversed.Residuals is null ? float.NaN : reversed.Residuals[baseIndex + m]);
                }
                else
                {
                    frame.SetMissing(m);
                }
            }
            session.Process(frame);
            var outBase = (frames - 1 - f) * n;
            for (var m = 0; m < n; m++)
            {
                var idx = outBase + m;
                if (accepted[idx])
                {
                    continue;
                }
                var pb = frame.Positions[m];
                var sb = frame.SdMetres[m];
                if (!pb.IsValid || !(sb > 0) || frame.Provenance[m] is SampleProvenance.Unavailable or SampleProvenance.Measured)
                {
                    continue;
                }
                var pf = positions[idx];
                var sf = realtimeSd[idx];
                if (!pf.IsValid || !(sf > 0) || float.IsPositiveInfinity(sf) || provenance[idx] == SampleProvenance.Unavailable)
                {
                    positions[idx] = pb;
                    provenance[idx] = frame.Provenance[m];
                    realtimeSd[idx] = sb;
                    residuals[idx] = sb;
                    continue;
                }
                positions[idx] = Blend(pf, sf, pb, sb, out var sd);
                if (sb < sf)
                {
                    provenance[idx] = frame.Provenance[m];
                }
                realtimeSd[idx] = sd;
                residuals[idx] = sd;
            }
        }
    }

    private static void FillFromSmoother(Take input, Take output, bool[] accepted, float[] realtimeSd, RepairOptions options, IProgress<double>? progress, double passShare)
    {
        var n = input.MarkerCount;
        var frames = input.FrameCount;
        // The smoother sees both ends of a gap, so it may trust the velocity for longer than the realtime
        // filter, which only guards against extrapolating one end for ever: its velocity fades over
        // SmootherFadeSeconds towards the marker's mean velocity over SmootherMeanVelocitySeconds (a walking
        // subject's progression). Measured against 0.15 s, 0.5 s, 2 s and no fade, and mean velocity off or
        // 2 s, on the tennis serve (50 Hz) and a 120 Hz walking take: the best overall.
        var settings = options.ToKalmanSettings() with
        {
            CoastTauSeconds = SmootherFadeSeconds,
            MeanVelocitySeconds = SmootherMeanVelocitySeconds,
        };
        var smoother = new RtsGapSmoother(frames, input.FrameRateHz, settings, options.MaxGapFrames);
        var series = new Vec3[frames];
        var smoothed = new Vec3[frames];
        var sd = new float[frames];
        var positions = output.Positions;
        var provenance = output.Provenance!;
        var residuals = output.Residuals!;
        var maxSd = options.MaxSdMetres;
        for (var m = 0; m < n; m++)
        {
            for (var f = 0; f < frames; f++)
            {
                var idx = f * n + m;
                series[f] = accepted[idx] ? positions[idx] : Vec3.Missing;
            }
            smoother.Smooth(series, smoothed, sd);
            for (var f = 0; f < frames; f++)
            {
                var idx = f * n + m;
                if (accepted[idx])
                {
                    if (options.SmoothMeasured && smoothed[f].IsValid)
                    {
                        positions[idx] = smoothed[f];
                        provenance[idx] = SampleProvenance.Smoothed;
                        residuals[idx] = sd[f];
                    }
                    continue;
                }
                // The smoother supersedes the realtime filter's own estimate; a later stage's estimate (rigid
                // body, skeleton) stays when it is more certain.
                var rtsOk = smoothed[f].IsValid && sd[f] <= maxSd;
                var stageEstimate = provenance[idx] is SampleProvenance.RigidBody or SampleProvenance.Skeleton
                    && !float.IsPositiveInfinity(realtimeSd[idx]);
                if (rtsOk && (!stageEstimate || !(realtimeSd[idx] <= sd[f])))
                {
                    positions[idx] = smoothed[f];
                    provenance[idx] = input.Positions[idx].IsValid ? SampleProvenance.Corrected : SampleProvenance.Predicted;
                    residuals[idx] = sd[f];
                }
            }
            progress?.Report(passShare + (1 - passShare) * (m + 1) / Math.Max(1, n));
        }
    }

    /// <summary>
    /// Offline: each gap or rejected sample whose reconstruction from the other markers of its frame
    /// (<see cref="PcaGapFiller"/>) is more certain than the passes' estimate is combined with it by inverse variance,
    /// with the reconstruction's provenance. The standard deviation of a sample is its residual here (set by the passes above).
    /// </summary>
    private static void FillFromPca(Take input, Take output, bool[] accepted, RepairOptions options)
    {
        // The passes' rejections count as missing for the model (a swap or spike must not train it): the filler
        // reads only accepted samples.
        if (PcaGapFiller.Fill(input, accepted) is not { } pca)
        {
            return;
        }
        var positions = output.Positions;
        var provenance = output.Provenance!;
        var residuals = output.Residuals!;
        var maxSd = options.MaxSdMetres;
        for (var i = 0; i < positions.Length; i++)
        {
            var sp = pca.Sd[i];
            if (accepted[i] || !(sp > 0) || sp > maxSd || !pca.Estimate[i].IsValid)
            {
                continue;
            }
            var current = positions[i];
            var sc = residuals[i];
            if (!current.IsValid || !(sc > 0) || provenance[i] == SampleProvenance.Unavailable)
            {
                positions[i] = pca.Estimate[i];
                provenance[i] = SampleProvenance.Reconstructed;
                residuals[i] = sp;
                continue;
            }
            if (sp >= sc)
            {
                // No better than what the passes found: left alone (a measured error on held-out frames is itself
                // an estimate, and blending in a weaker fill only helps when both are exactly honest).
                continue;
            }
            positions[i] = Blend(current, sc, pca.Estimate[i], sp, out var sd);
            provenance[i] = SampleProvenance.Reconstructed;
            residuals[i] = sd;
        }
    }

    /// <summary>The inverse-variance blend of two estimates of one sample (independent errors: the two passes, or a pass
    /// and the reconstruction), with its standard deviation (per axis, metres).</summary>
    private static Vec3 Blend(Vec3 a, float sdA, Vec3 b, float sdB, out float sd)
    {
        var wa = 1.0 / ((double)sdA * sdA);
        var wb = 1.0 / ((double)sdB * sdB);
        sd = (float)Math.Sqrt(1.0 / (wa + wb));
        return (a * wa + b * wb) * (1.0 / (wa + wb));
    }

    /// <summary>Per marker counts; <paramref name="inputValid"/>, when given, says which input samples were measured
    /// (the input was repaired in place).</summary>
    private static MarkerRepairCounts[] Count(Take input, Take output, bool[]? inputValid)
    {
        var n = input.MarkerCount;
        var counts = new MarkerRepairCounts[n];
        var provenance = output.Provenance!;
        for (var m = 0; m < n; m++)
        {
            int measured = 0, filled = 0, corrected = 0, unavailable = 0;
            for (var f = 0; f < input.FrameCount; f++)
            {
                var idx = f * n + m;
                var prov = provenance[idx];
                if (prov == SampleProvenance.Unavailable)
                {
                    unavailable++;
                }
                else if (!(inputValid is null ? input.Positions[idx].IsValid : inputValid[idx]))
                {
                    filled++;
                }
                else if (prov is SampleProvenance.Measured or SampleProvenance.Smoothed)
                {
                    measured++;
                }
                else
                {
                    corrected++;
                }
            }
            counts[m] = new MarkerRepairCounts(input.MarkerNames[m], measured, filled, corrected, unavailable);
        }
        return counts;
    }
}
