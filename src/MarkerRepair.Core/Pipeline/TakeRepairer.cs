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
/// <item><see cref="RepairMode.Offline"/>: the realtime pass decides which measurements are good (jumps, swaps);
/// runs of rejections that turned out to be real motion get their measurements back, and jumps recognised late lose
/// theirs. Every other sample is then estimated by each source that can: the forward pass, the same pass over the
/// time-reversed take (with stages), each marker's accepted measurements smoothed forward and backward
/// (<see cref="RtsGapSmoother"/>) and the reconstruction from the other markers (<see cref="PcaGapFiller"/>); their
/// robust inverse-variance fusion (<see cref="OfflineEstimates"/>) is the output. Measured clean samples still pass
/// through unchanged (unless <see cref="RepairOptions.SmoothMeasured"/>).</item>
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
            var estimates = new OfflineEstimates(accepted!);
            if (stageFactory is not null)
            {
                RunBackwardPass(input, accepted!, estimates, passOptions, stageFactory);
            }
            if (PcaGapFiller.Fill(input, accepted!) is { } pca)
            {
                estimates.UseReconstruction(pca.Estimate, pca.Sd, options.MaxSdMetres);
            }
            // The smoother runs marker by marker, and each sample is fused as soon as its smoothed estimate is known.
            SmoothAndFuse(input, output, accepted!, realtimeSd!, estimates, options, progress, passShare);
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
                    // No realtime estimate: the offline estimates replace it, or the measurement stays.
                    accepted[idx] = false;
                    realtimeSd[idx] = float.PositiveInfinity;
                }
            }
        }
    }

    /// <summary>
    /// Offline with stages: the same realtime pass over the time-reversed take (the stages built for it), so
    /// every gap is also bridged from its far side. Its estimate of each sample the forward pass did not accept (with
    /// the standard deviation it states, which grows with the time from its own side) is kept for the fusion.
    /// </summary>
    private static void RunBackwardPass(Take input, bool[] accepted, OfflineEstimates estimates, RepairOptions passOptions, Func<Take, IReadOnlyList<IFrameStage>> stageFactory)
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
                if (accepted[idx] || frame.Provenance[m] is SampleProvenance.Unavailable or SampleProvenance.Measured)
                {
                    continue;
                }
                estimates.SetBackward(idx, frame.Positions[m], frame.SdMetres[m], frame.Provenance[m]);
            }
        }
    }

    private static void SmoothAndFuse(Take input, Take output, bool[] accepted, float[] forwardSd, OfflineEstimates estimates, RepairOptions options, IProgress<double>? progress, double passShare)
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
            ScaleByLocalInnovations(series, smoother.InnovationNis, sd, (int)Math.Round(InnovationWindowSeconds * input.FrameRateHz));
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
                var ok = smoothed[f].IsValid && sd[f] <= maxSd;
                estimates.Fuse(idx, output, forwardSd[idx], ok ? smoothed[f] : Vec3.Missing, ok ? sd[f] : float.NaN,
                    input.Positions[idx].IsValid ? SampleProvenance.Corrected : SampleProvenance.Predicted);
            }
            progress?.Report(passShare + (1 - passShare) * (m + 1) / Math.Max(1, n));
        }
    }

    /// <summary>Time either side of a gap over which the smoother's one-frame innovations scale its uncertainty, seconds.</summary>
    internal const double InnovationWindowSeconds = 0.5;

    /// <summary>
    /// Scales the smoother's standard deviation over each gap of <paramref name="series"/> by the square root of the
    /// mean normalised innovation squared per axis (at least 1) of its one-frame predictions within
    /// <paramref name="window"/> frames either side of the gap: where the marker's motion has just outrun the model
    /// (a tossing arm at its peak), the model's own covariance understates a gap's error by as much. Measured with
    /// <c>evaluate --mode offline</c>: the tennis serve's whole segments at 14 frames (<c>--gaps 14,30,60 --scenario
    /// single,segment,multi</c>) 59.7 -> 44.4 mm, where the smoother had been 130 mm off stating 27 mm per axis; over every
    /// offline cell of the seven evaluations the geometric mean moved from 0.821 to 0.819 of the error before the fusion's
    /// consistency test.
    /// </summary>
    internal static void ScaleByLocalInnovations(ReadOnlySpan<Vec3> series, ReadOnlySpan<double> nis, Span<float> sd, int window)
    {
        var f = 0;
        while (f < series.Length)
        {
            if (series[f].IsValid)
            {
                f++;
                continue;
            }
            var start = f;
            while (f < series.Length && !series[f].IsValid)
            {
                f++;
            }
            double sum = 0;
            var count = 0;
            for (var k = Math.Max(0, start - window); k < Math.Min(series.Length, f + window); k++)
            {
                if (double.IsFinite(nis[k]))
                {
                    sum += nis[k];
                    count++;
                }
            }
            if (count < 3)
            {
                continue;
            }
            var scale = (float)Math.Sqrt(Math.Max(1.0, sum / count / 3));
            for (var k = start; k < f; k++)
            {
                sd[k] *= scale;
            }
        }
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
