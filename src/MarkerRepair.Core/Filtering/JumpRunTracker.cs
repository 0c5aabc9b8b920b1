using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Filtering;

/// <summary>
/// Tells a marker that truly moved fast from a spike, over the run of consecutive measurements the jump
/// test rejected. While a run lasts the filter only predicts from the last accepted state (the anchor:
/// position x_a, velocity v_a, time t_a), so each rejected measurement has a deviation
/// <c>d(t) = z(t) - (x_a + v_a (t - t_a))</c>.
/// <list type="bullet">
/// <item>A real sudden move (a change of velocity: a hit, a foot strike, a filter lagging an acceleration)
/// starts where the track was: d grows from zero, and the line through the first two deviations passes
/// within <c>tolerance + |beta| tau1</c> of zero at t_a (beta the change of velocity, tau1 the time from
/// the anchor to the first rejected frame, somewhere in which the change happened). It is accepted after <c>reacquireFrames</c> rejected frames
/// (default 2: one frame replaced, the second passes through).</item>
/// <item>A spike or a mis-track is a step: d is already large at t_a. It is accepted only if it stays
/// self-consistent for <c>acceptStepAfterFrames</c> frames (longer than a spike: it was the prediction
/// that was wrong).</item>
/// <item>After a gap (no accepted measurement just before the run), the prediction has no authority:
/// the run anchors at its own first point, so two consistent measurements are accepted.</item>
/// </list>
/// <item>A spike is a nearly constant offset: its deviation changes no faster than the marker's own
/// acceleration bends the track (<c>tolerance + 1.5 sigmaA tau^2</c> since the anchor). A deviation that
/// drifts faster than that (a whip at 50 Hz that the constant-velocity prediction cannot follow) means
/// the prediction is wrong, not the measurement: the run is accepted at once.</item>
/// A run is coherent while each new point lies within <c>tolerance + MaxAcceleration dt^2</c> of the
/// straight-line extrapolation of the two before it; an incoherent point restarts the run at itself,
/// without anchor. Preallocated per marker; allocation-free.
/// </summary>
internal sealed class JumpRunTracker
{
    /// <summary>The largest acceleration a tracked marker's path is expected to show, m/s^2 (a racket arm's peak).</summary>
    public const double MaxAcceleration = 300.0;

    private readonly int _reacquireFrames;
    private readonly int _acceptStepAfterFrames;
    private readonly double _tolerance;

    private readonly int[] _length;
    private readonly bool[] _anchorOk;
    private readonly bool[] _runFromAnchor;
    private readonly Vec3[] _anchorPosition;
    private readonly Vec3[] _anchorVelocity;
    private readonly double[] _anchorTime;
    private readonly Vec3[] _firstDeviation;
    private readonly double[] _firstTau;
    private readonly Vec3[] _velocity;
    private readonly Vec3[] _p1;
    private readonly Vec3[] _p2;
    private readonly double[] _t1;
    private readonly double[] _t2;

    public JumpRunTracker(int markerCount, int reacquireFrames, int acceptStepAfterFrames, double toleranceMetres)
    {
        _reacquireFrames = reacquireFrames;
        _acceptStepAfterFrames = acceptStepAfterFrames;
        _tolerance = toleranceMetres;
        _length = new int[markerCount];
        _anchorOk = new bool[markerCount];
        _runFromAnchor = new bool[markerCount];
        _anchorPosition = new Vec3[markerCount];
        _anchorVelocity = new Vec3[markerCount];
        _anchorTime = new double[markerCount];
        _firstDeviation = new Vec3[markerCount];
        _firstTau = new double[markerCount];
        _velocity = new Vec3[markerCount];
        _p1 = new Vec3[markerCount];
        _p2 = new Vec3[markerCount];
        _t1 = new double[markerCount];
        _t2 = new double[markerCount];
    }

    /// <summary>Rejected frames in the marker's current run (0 when none).</summary>
    public int RunLength(int marker) => _length[marker];

    /// <summary>The velocity estimated from the run when it was accepted, metres per second.</summary>
    public Vec3 RunVelocity(int marker) => _velocity[marker];

    /// <summary>Ends the run (an accepted measurement, a gap or a reset).</summary>
    public void Clear(int marker) => _length[marker] = 0;

    /// <summary>Ends every run.</summary>
    public void ClearAll() => Array.Clear(_length);

    /// <summary>Starts a run at its first rejected measurement.</summary>
    /// <param name="marker">Marker index.</param>
    /// <param name="anchorPosition">Last accepted position (metres); ignored after a gap.</param>
    /// <param name="anchorVelocity">Filter velocity at the anchor, or the predicted velocity after a gap (m/s).</param>
    /// <param name="anchorTime">Time of the anchor, seconds.</param>
    /// <param name="afterGap">True when the frame before had no accepted measurement.</param>
    /// <param name="timeSeconds">Time of this measurement.</param>
    /// <param name="z">The rejected measurement, metres.</param>
    public void Start(int marker, Vec3 anchorPosition, Vec3 anchorVelocity, double anchorTime, bool afterGap, double timeSeconds, Vec3 z)
    {
        _length[marker] = 1;
        if (afterGap)
        {
            anchorPosition = z;
            anchorTime = timeSeconds;
        }
        _anchorPosition[marker] = anchorPosition;
        _anchorVelocity[marker] = anchorVelocity;
        _anchorTime[marker] = anchorTime;
        _anchorOk[marker] = true;
        _runFromAnchor[marker] = true;
        _firstTau[marker] = timeSeconds - anchorTime;
        _firstDeviation[marker] = z - (anchorPosition + anchorVelocity * (timeSeconds - anchorTime));
        _velocity[marker] = anchorVelocity;
        _p1[marker] = z;
        _t1[marker] = timeSeconds;
        _p2[marker] = z;
        _t2[marker] = timeSeconds;
    }

    /// <summary>
    /// True when <paramref name="z"/> (metres, at <paramref name="timeSeconds"/>) continues the run's own track:
    /// within <c>tolerance + MaxAcceleration dt^2</c> of the straight line through its last two points (or, after
    /// one point, of that point moved by <paramref name="velocity"/>). A long spike whose prediction has grown
    /// uncertain enough to pass the gate still continues its run, and is not taken for the end of it.
    /// </summary>
    public bool Continues(int marker, double timeSeconds, Vec3 z, Vec3 velocity)
    {
        if (_length[marker] == 0)
        {
            return false;
        }
        var dt = timeSeconds - _t2[marker];
        var allowed = _tolerance + MaxAcceleration * dt * dt;
        return DepartureSquared(marker, timeSeconds, z, velocity) <= allowed * allowed;
    }

    /// <summary>The squared distance (m^2) from <paramref name="z"/> (metres, at <paramref name="timeSeconds"/>) to where
    /// the run's own track puts this frame: the straight line through its last two points, or after one point that point
    /// moved by <paramref name="velocity"/> (m/s). 0 without a run.</summary>
    public double DepartureSquared(int marker, double timeSeconds, Vec3 z, Vec3 velocity)
    {
        if (_length[marker] == 0)
        {
            return 0;
        }
        var dt = timeSeconds - _t2[marker];
        var span = _t2[marker] - _t1[marker];
        var expected = _length[marker] >= 2 && span > 0
            ? _p2[marker] + (_p2[marker] - _p1[marker]) * (dt / span)
            : _p2[marker] + velocity * dt;
        return (z - expected).LengthSquared;
    }

    /// <summary>Extends the run with the next rejected measurement and decides; <paramref name="accelerationSd"/>
    /// is the marker's current sigmaA (m/s^2), which scales how far a consistent track may curve.</summary>
    public ReacquireDecision Add(int marker, double timeSeconds, Vec3 z, double accelerationSd)
    {
        var n = _length[marker] + 1;
        var dt = timeSeconds - _t2[marker];
        if (n >= 3)
        {
            // Coherence: straight-line extrapolation of the two points before, within what a physical
            // acceleration can bend a marker's track in one frame.
            var span = _t2[marker] - _t1[marker];
            var expected = span > 0 ? _p2[marker] + (_p2[marker] - _p1[marker]) * (dt / span) : _p2[marker];
            var allowed = _tolerance + MaxAcceleration * dt * dt;
            if ((z - expected).LengthSquared > allowed * allowed)
            {
                // Not a track: restart the run at this point, anchor lost.
                _length[marker] = 1;
                _anchorOk[marker] = false;
                _runFromAnchor[marker] = false;
                _p1[marker] = z;
                _t1[marker] = timeSeconds;
                _p2[marker] = z;
                _t2[marker] = timeSeconds;
                return ReacquireDecision.Reject;
            }
        }
        else if (_anchorOk[marker])
        {
            // n == 2: the line through the first two deviations, extrapolated back to the anchor time.
            var tau2 = timeSeconds - _anchorTime[marker];
            var d2 = z - (_anchorPosition[marker] + _anchorVelocity[marker] * tau2);
            var d1 = _firstDeviation[marker];
            var tau1 = _firstTau[marker];
            var beta = tau2 > tau1 ? (d2 - d1) / (tau2 - tau1) : Vec3.Zero;
            var alpha = d1 - beta * tau1;
            // The change of velocity happened somewhere between the anchor and the first rejected frame,
            // which moves the intercept by up to |beta| tau1.
            var allowed = _tolerance + beta.Length * tau1;
            _anchorOk[marker] = alpha.LengthSquared <= allowed * allowed;
            _velocity[marker] = _anchorVelocity[marker] + beta;
        }

        _length[marker] = n;
        _p1[marker] = _p2[marker];
        _t1[marker] = _t2[marker];
        _p2[marker] = z;
        _t2[marker] = timeSeconds;

        // A spike is a (nearly) constant offset from the track: its deviation from the anchor's extrapolation
        // changes no faster than the marker's own acceleration can bend the track. A coherent run (three
        // points or more) whose deviation changes faster means the prediction is what is wrong.
        var tau = timeSeconds - _anchorTime[marker];
        var drift = z - (_anchorPosition[marker] + _anchorVelocity[marker] * tau) - _firstDeviation[marker];
        var drifted = _tolerance + 1.5 * accelerationSd * tau * tau;
        if (n >= 3 && _runFromAnchor[marker] && drift.LengthSquared > drifted * drifted)
        {
            _velocity[marker] = dt > 0 ? (z - _p1[marker]) / dt : _velocity[marker];
            return ReacquireDecision.AcceptMotion;
        }
        if (_anchorOk[marker] && n >= _reacquireFrames)
        {
            if (n >= 3)
            {
                _velocity[marker] = dt > 0 ? (z - _p1[marker]) / dt : _velocity[marker];
            }
            return ReacquireDecision.AcceptMotion;
        }
        if (n >= _acceptStepAfterFrames)
        {
            _velocity[marker] = dt > 0 ? (z - _p1[marker]) / dt : Vec3.Zero;
            return ReacquireDecision.AcceptStep;
        }
        return ReacquireDecision.Reject;
    }
}
