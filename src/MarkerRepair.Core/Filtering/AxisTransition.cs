namespace MarkerRepair.Core.Filtering;

/// <summary>
/// One prediction step of a per-axis constant-velocity filter: the transition
/// <c>A = [[1, F01], [0, F11]]</c> and the process noise <c>Q = [[Q00, Q01], [Q01, Q11]]</c>.
/// Units: seconds, metres, metres per second. Shared by the three axes of every marker that takes the
/// same step (noise is isotropic), so it is computed once per frame, not per marker.
/// </summary>
/// <param name="F01">Position gain from velocity, seconds (dt for the paper's constant-velocity model).</param>
/// <param name="F11">Velocity carried over (1 for the paper's model, below 1 when coasting with decay).</param>
/// <param name="Q00">Process noise on position, m^2.</param>
/// <param name="Q01">Process noise position-velocity covariance, m^2/s.</param>
/// <param name="Q11">Process noise on velocity, m^2/s^2.</param>
/// <param name="B0">Control gain of the position from the mean velocity u (seconds): the paper's B u of equation (4).</param>
/// <param name="B1">Control gain of the velocity from the mean velocity u (dimensionless).</param>
internal readonly record struct AxisTransition(double F01, double F11, double Q00, double Q01, double Q11, double B0 = 0, double B1 = 0)
{
    /// <summary>The identity step (dt = 0).</summary>
    public static readonly AxisTransition None = new(0, 1, 0, 0, 0);

    /// <summary>
    /// The paper's transition, equation (11): <c>A = [[1, dt], [0, 1]]</c>, with piecewise-constant white
    /// acceleration noise: the acceleration is an independent N(0, sigmaA^2) over each step, entering
    /// through <c>G = [dt^2/2, dt]</c>, so <c>Q = sigmaA^2 G G^T</c>. One step's prediction error then has
    /// the scale of the real one (a dt^2 / 2) at any frame rate.
    /// </summary>
    /// <param name="dtSeconds">Step length in seconds (a dropped frame makes it longer).</param>
    /// <param name="accelerationVariance">sigmaA^2 in m^2/s^4.</param>
    public static AxisTransition ConstantVelocity(double dtSeconds, double accelerationVariance)
    {
        var g0 = 0.5 * dtSeconds * dtSeconds;
        var g1 = dtSeconds;
        return new AxisTransition(dtSeconds, 1.0, accelerationVariance * g0 * g0, accelerationVariance * g0 * g1, accelerationVariance * g1 * g1);
    }

    /// <summary>This step with its process noise scaled by <paramref name="accelerationVariance"/> (m^2/s^4):
    /// build the transition once per frame with sigmaA^2 = 1, then scale it per marker.</summary>
    public AxisTransition WithAccelerationVariance(double accelerationVariance) =>
        this with { Q00 = Q00 * accelerationVariance, Q01 = Q01 * accelerationVariance, Q11 = Q11 * accelerationVariance };

    /// <summary>
    /// This coasting step with the uncertainty of the faded velocity kept honest: as the velocity estimate fades
    /// towards the mean, the marker's real velocity is still unknown with the marker's own velocity variance
    /// <paramref name="velocityVariance"/> (m^2/s^2, per axis), so <c>Q11</c> gains <c>velocityVariance (1 - F11^2)</c>
    /// (the stationary variance of a velocity that forgets at that rate). A long gap's standard deviation then
    /// grows like the distance the marker typically travels, not like the faded model's near-standstill.
    /// </summary>
    public AxisTransition WithVelocityUncertainty(double velocityVariance) =>
        this with { Q11 = Q11 + velocityVariance * (1.0 - F11 * F11) };

    /// <summary>
    /// The step used while a marker coasts without measurements (its previous step had no update). Its
    /// velocity fades from the last estimate towards the marker's long-term mean velocity u (the control
    /// input of equation (4), <c>x- = A x + B u</c>) as <c>g(s) = exp(-s^2 / (2 tau^2))</c>, s the time since the
    /// last update: nearly the paper's constant velocity for a short gap, and for a long one the last position
    /// plus about <c>1.25 tau</c> times the last velocity (plus the drift u) instead of a straight line for ever.
    /// For the step from <paramref name="elapsedSeconds"/> to <c>elapsed + dt</c>:
    /// <c>A = [[1, F01], [0, F11]]</c> with <c>F11 = g(s1) / g(s0)</c>, <c>F01</c> its integral over the step
    /// (midpoint rule), <c>B = [dt - F01, 1 - F11]</c>. Same noise as <see cref="ConstantVelocity"/>.
    /// An infinite tau is the paper's transition.
    /// </summary>
    /// <param name="dtSeconds">Step length, seconds.</param>
    /// <param name="elapsedSeconds">Time from the last update to the start of this step, seconds.</param>
    /// <param name="tauSeconds">Fade time constant, seconds.</param>
    /// <param name="accelerationVariance">sigmaA^2, m^2/s^4 (1 to scale per marker later).</param>
    public static AxisTransition Coasting(double dtSeconds, double elapsedSeconds, double tauSeconds, double accelerationVariance)
    {
        var noise = ConstantVelocity(dtSeconds, accelerationVariance);
        if (double.IsPositiveInfinity(tauSeconds) || !(tauSeconds > 0))
        {
            return noise;
        }
        var s0 = elapsedSeconds;
        var s1 = elapsedSeconds + dtSeconds;
        var mid = elapsedSeconds + 0.5 * dtSeconds;
        var k = 1.0 / (2.0 * tauSeconds * tauSeconds);
        var f11 = Math.Exp(-(s1 * s1 - s0 * s0) * k);
        var f01 = dtSeconds * Math.Exp(-(mid * mid - s0 * s0) * k);
        return noise with { F01 = f01, F11 = f11, B0 = dtSeconds - f01, B1 = 1.0 - f11 };
    }
}
