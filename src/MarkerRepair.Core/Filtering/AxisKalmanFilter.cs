namespace MarkerRepair.Core.Filtering;

/// <summary>
/// The constant-velocity Kalman filter of one axis of one marker: state <c>[x, v]</c> (metres, metres per
/// second) and its 2x2 covariance <c>P = [[P00, P01], [P01, P11]]</c>.
/// <para>
/// Why per axis: with isotropic measurement noise (R = r I3) and isotropic process noise (Q = Q1 (x) I3)
/// the 6-state filter's covariance stays block-diagonal by axis for ever (nothing couples x, y and z), so
/// three independent 2x2 filters give exactly the 6-state result while costing a few multiply-adds
/// each instead of 6x6 products and a 3x3 inverse (about ten times cheaper, and no allocation).
/// </para>
/// <para>
/// <see cref="Predict"/> and the updates are kept apart (a missing measurement simply skips the
/// update), and each line is named by its equation in Wu and Boulanger: (4) and (5) predict, (6) gain,
/// (7) state correction, (8) covariance correction. A mutable struct kept in arrays owned by the session
/// and changed through <c>ref</c>; no allocation.
/// </para>
/// </summary>
internal struct AxisKalmanFilter
{
    /// <summary>Position, metres.</summary>
    public double X;

    /// <summary>Velocity, metres per second.</summary>
    public double V;

    /// <summary>Position variance, m^2.</summary>
    public double P00;

    /// <summary>Position-velocity covariance, m^2/s.</summary>
    public double P01;

    /// <summary>Velocity variance, m^2/s^2.</summary>
    public double P11;

    /// <summary>Starts the filter at a state with a covariance.</summary>
    public void Initialize(double x, double v, double p00, double p01, double p11)
    {
        X = x;
        V = v;
        P00 = p00;
        P01 = p01;
        P11 = p11;
    }

    /// <summary>Prediction step: equations (4) and (5), with A = [[1, F01], [0, F11]] and the control
    /// input <paramref name="u"/> (the marker's mean velocity on this axis, m/s) entering through B = [B0, B1]
    /// (zero for the paper's constant-velocity step).</summary>
    public void Predict(in AxisTransition a, double u = 0)
    {
        // (4) x- = A x + B u  (the paper's (9)/(10): x_t = x_{t-1} + v_{t-1} dt when B = 0)
        X += a.F01 * V + a.B0 * u;
        V = a.F11 * V + a.B1 * u;

        // (5) P- = A P A^T + Q
        var p00 = P00 + 2.0 * a.F01 * P01 + a.F01 * a.F01 * P11 + a.Q00;
        var p01 = a.F11 * (P01 + a.F01 * P11) + a.Q01;
        var p11 = a.F11 * a.F11 * P11 + a.Q11;
        P00 = p00;
        P01 = p01;
        P11 = p11;
    }

    /// <summary>The innovation variance <c>H P- H^T + R</c> of a position measurement with variance <paramref name="r"/> (m^2).</summary>
    public readonly double InnovationVariance(double r) => P00 + r;

    /// <summary>Correction with a position measurement <paramref name="z"/> (metres) of variance <paramref name="r"/> (m^2): H = [1, 0].</summary>
    public void UpdatePosition(double z, double r)
    {
        // (6) K = P- H^T (H P- H^T + R)^-1
        var s = P00 + r;
        var k0 = P00 / s;
        var k1 = P01 / s;

        // (7) x = x- + K (z - H x-)
        var y = z - X;
        X += k0 * y;
        V += k1 * y;

        // (8) P = (I - K H) P-
        var p00 = (1.0 - k0) * P00;
        var p01 = (1.0 - k0) * P01;
        var p11 = P11 - k1 * P01;
        P00 = p00;
        P01 = p01;
        P11 = p11;
    }

    /// <summary>
    /// Correction with a position <paramref name="z"/> and the paper's piecewise velocity
    /// <paramref name="zv"/> (metres per second) as a pseudo-measurement: H = I (2x2), measurement covariance
    /// <c>R = [[r, rpv], [rpv, rvv]]</c> (the velocity shares the position's noise, hence rpv).
    /// </summary>
    public void UpdatePositionAndVelocity(double z, double zv, double r, double rpv, double rvv)
    {
        // (6) K = P- H^T (H P- H^T + R)^-1 with H = I: S = P- + R, K = P- S^-1
        var s00 = P00 + r;
        var s01 = P01 + rpv;
        var s11 = P11 + rvv;
        var det = s00 * s11 - s01 * s01;
        var i00 = s11 / det;
        var i01 = -s01 / det;
        var i11 = s00 / det;
        var k00 = P00 * i00 + P01 * i01;
        var k01 = P00 * i01 + P01 * i11;
        var k10 = P01 * i00 + P11 * i01;
        var k11 = P01 * i01 + P11 * i11;

        // (7) x = x- + K (z - H x-)
        var y0 = z - X;
        var y1 = zv - V;
        X += k00 * y0 + k01 * y1;
        V += k10 * y0 + k11 * y1;

        // (8) P = (I - K H) P-  (K P- is symmetric; the two off-diagonal terms are averaged against rounding)
        var p00 = P00 - (k00 * P00 + k01 * P01);
        var p01a = P01 - (k00 * P01 + k01 * P11);
        var p01b = P01 - (k10 * P00 + k11 * P01);
        var p11 = P11 - (k10 * P01 + k11 * P11);
        P00 = p00;
        P01 = 0.5 * (p01a + p01b);
        P11 = p11;
    }
}
