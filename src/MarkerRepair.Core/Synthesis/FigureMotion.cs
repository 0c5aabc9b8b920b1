using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Synthesis;

/// <summary>
/// The figure's motion: walking with arm swing (gait phase, cadence about 0.9 strides/s, 1.25 m/s),
/// standing spells with reaching of either arm or both, heading changes (random turns, turning on the
/// spot and a steering term that keeps the subject within about 5 m of the origin), all joint angles
/// smooth (sums of sinusoids blended by <see cref="ActivitySchedule"/>). The body is lifted so that its
/// lowest foot marker stays 10 to 25 mm above the floor (y = 0; a soft minimum over the foot markers,
/// so the height stays smooth). Stepped frame by frame because the path is the integral of speed and
/// heading. World frame: Y up, right-handed, metres. Not thread-safe.
/// </summary>
internal sealed class FigureMotion
{
    private const double StrideHz = 0.9;
    private const double WalkSpeedMetresPerSecond = 1.25;

    private static readonly Vec3 AxisX = new(1, 0, 0);
    private static readonly Vec3 AxisY = new(0, 1, 0);
    private static readonly Vec3 AxisZ = new(0, 0, 1);

    private const double FootMarkerClearanceMetres = 0.008;
    private const double SoftMinMetres = 0.015;

    private readonly ActivitySchedule _schedule;
    private readonly (int Segment, Vec3 Offset)[] _footMarkers;
    private readonly SmoothSignal _turn;
    private readonly SmoothSignal _cadence;
    private readonly SmoothSignal _reachL;
    private readonly SmoothSignal _reachR;
    private readonly SmoothSignal _reachHeightL;
    private readonly SmoothSignal _reachHeightR;
    private readonly SmoothSignal _reachSpreadL;
    private readonly SmoothSignal _reachSpreadR;
    private readonly SmoothSignal _lean;
    private readonly SmoothSignal _headYaw;
    private readonly SmoothSignal _headPitch;
    private readonly SmoothSignal _pronationL;
    private readonly SmoothSignal _pronationR;
    private readonly SmoothSignal[] _jitter;
    private readonly Quat[] _local = new Quat[FigureDefinition.SegmentCount];

    private double _heading;
    private double _phase;
    private double _x;
    private double _z;

    public FigureMotion(Xoshiro256 rng, double seconds)
    {
        _schedule = new ActivitySchedule(rng, seconds);
        var feet = new List<(int, Vec3)>();
        foreach (var m in FigureDefinition.Markers)
        {
            if (m.Segment is FigureDefinition.LFoot or FigureDefinition.RFoot)
            {
                feet.Add((m.Segment, m.OffsetMetres));
            }
        }
        _footMarkers = [.. feet];
        _turn = new SmoothSignal(rng, 0.03, 0.2);
        _cadence = new SmoothSignal(rng, 0.02, 0.1);
        _reachL = new SmoothSignal(rng, 0.06, 0.25);
        _reachR = new SmoothSignal(rng, 0.06, 0.25);
        _reachHeightL = new SmoothSignal(rng, 0.05, 0.3);
        _reachHeightR = new SmoothSignal(rng, 0.05, 0.3);
        _reachSpreadL = new SmoothSignal(rng, 0.05, 0.3);
        _reachSpreadR = new SmoothSignal(rng, 0.05, 0.3);
        _lean = new SmoothSignal(rng, 0.05, 0.2);
        _headYaw = new SmoothSignal(rng, 0.05, 0.4);
        _headPitch = new SmoothSignal(rng, 0.05, 0.4);
        _pronationL = new SmoothSignal(rng, 0.1, 0.5);
        _pronationR = new SmoothSignal(rng, 0.1, 0.5);
        _jitter = new SmoothSignal[FigureDefinition.SegmentCount * 3];
        for (var i = 0; i < _jitter.Length; i++)
        {
            _jitter[i] = new SmoothSignal(rng, 0.15, 0.8);
        }
        _heading = rng.Uniform(-Math.PI, Math.PI);
        _phase = rng.Uniform(0, 2 * Math.PI);
    }

    /// <summary>
    /// Advances the motion to time <paramref name="t"/> (seconds; <paramref name="dt"/> since the previous
    /// call, 0 on the first) and writes each segment's world orientation and origin (metres).
    /// </summary>
    public void Step(double t, double dt, Span<Quat> rotations, Span<Vec3> origins)
    {
        var (w, levelL, levelR) = _schedule.At(t);
        var rL = levelL * (0.75 + 0.25 * _reachL.At(t));
        var rR = levelR * (0.75 + 0.25 * _reachR.At(t));
        var rMax = Math.Max(rL, rR);

        Integrate(t, dt, w);

        var phiR = _phase;
        var phiL = _phase + Math.PI;

        // Pelvis: heading, gait rotation and list, lateral sway (the vertical bob comes from the legs and the floor).
        var pelvisOsc = 0.08 * w * Math.Sin(phiR) + J(FigureDefinition.Pelvis, 1, 0.02);
        var yaw = Quat.FromAxisAngle(AxisY, _heading);
        var pelvis = yaw
            * Quat.FromAxisAngle(AxisY, pelvisOsc)
            * Quat.FromAxisAngle(AxisX, 0.04 * w * Math.Cos(phiR) + J(FigureDefinition.Pelvis, 0, 0.015))
            * Quat.FromAxisAngle(AxisZ, -0.03 + J(FigureDefinition.Pelvis, 2, 0.015));
        var squat = 0.05 * rMax * (0.5 + 0.5 * _lean.At(t));
        var sway = yaw.Rotate(new Vec3(0, 0, 0.015 * w * Math.Sin(phiR)));
        rotations[FigureDefinition.Pelvis] = pelvis;
        origins[FigureDefinition.Pelvis] = new Vec3(_x, FigureDefinition.PelvisHeightMetres, _z) + sway;

        // Trunk: counter-rotation while walking, lean and twist towards a reaching arm.
        var lean = 0.06 + 0.3 * rMax * (0.5 + 0.5 * _lean.At(t));
        var twist = -0.14 * w * Math.Sin(phiR) + 0.3 * (rR - rL) + J(FigureDefinition.Thorax, 1, 0.04);
        _local[FigureDefinition.Thorax] = Joint(-lean + J(FigureDefinition.Thorax, 2, 0.03), J(FigureDefinition.Thorax, 0, 0.03), twist);

        // Head: looks around, roughly keeps facing the heading.
        var headYaw = 0.35 * _headYaw.At(t) - 0.8 * (twist + pelvisOsc);
        _local[FigureDefinition.Head] = Joint(0.05 + 0.5 * lean + 0.12 * _headPitch.At(t), J(FigureDefinition.Head, 0, 0.03), headYaw);

        Arm(t, w, rL, phiL, -1, FigureDefinition.LUpperArm, FigureDefinition.LForearm, _reachHeightL, _reachSpreadL, _pronationL);
        Arm(t, w, rR, phiR, 1, FigureDefinition.RUpperArm, FigureDefinition.RForearm, _reachHeightR, _reachSpreadR, _pronationR);
        Leg(w, squat, phiL, -1, FigureDefinition.LThigh, FigureDefinition.LShank, FigureDefinition.LFoot);
        Leg(w, squat, phiR, 1, FigureDefinition.RThigh, FigureDefinition.RShank, FigureDefinition.RFoot);

        var segments = FigureDefinition.Segments;
        for (var s = 1; s < segments.Count; s++)
        {
            var parent = segments[s].Parent;
            rotations[s] = rotations[parent] * _local[s];
            origins[s] = origins[parent] + rotations[parent].Rotate(segments[s].JointOffsetMetres);
        }

        // Ground: lift the body so the soft minimum of the foot markers' heights sits at the clearance.
        var sum = 0.0;
        foreach (var (segment, offset) in _footMarkers)
        {
            var y = (origins[segment] + rotations[segment].Rotate(offset)).Y;
            sum += Math.Exp(-(y - FootMarkerClearanceMetres) / SoftMinMetres);
        }
        var lift = new Vec3(0, SoftMinMetres * Math.Log(sum), 0);
        for (var s = 0; s < segments.Count; s++)
        {
            origins[s] += lift;
        }

        double J(int segment, int axis, double amplitude) => amplitude * _jitter[segment * 3 + axis].At(t);
    }

    private void Integrate(double t, double dt, double w)
    {
        if (dt <= 0)
        {
            return;
        }
        var omega = (0.25 + 0.6 * (1 - w)) * _turn.At(t);
        var d = Math.Sqrt(_x * _x + _z * _z);
        if (d > 1e-9)
        {
            var toCentre = Math.Atan2(_z / d, -_x / d);
            omega += 1.2 * Math.Sin(toCentre - _heading) * SmoothStep((d - 2.0) / 2.5);
        }
        _heading += omega * dt;
        var speed = WalkSpeedMetresPerSecond * w;
        _x += speed * Math.Cos(_heading) * dt;
        _z -= speed * Math.Sin(_heading) * dt;
        _phase += 2 * Math.PI * (StrideHz + 0.05 * _cadence.At(t)) * dt;
    }

    private void Arm(double t, double w, double r, double phi, double s, int upper, int fore,
        SmoothSignal height, SmoothSignal spread, SmoothSignal pronation)
    {
        var flex = -0.32 * w * Math.Sin(phi) + r * (0.9 + 1.0 * (0.5 + 0.5 * height.At(t))) + Jit(upper, 2, 0.05, t);
        var abd = -s * (0.12 + 0.25 * r * (0.5 + 0.5 * spread.At(t)) + Jit(upper, 0, 0.04, t));
        var axial = s * (0.1 + Jit(upper, 1, 0.1, t));
        _local[upper] = Joint(flex, abd, axial);

        var elbowWalk = 0.35 + 0.35 * w * (0.5 - 0.5 * Math.Sin(phi));
        var elbowReach = 0.1 + 1.2 * (0.5 + 0.5 * height.At(t + 1.7));
        var elbow = (1 - r) * elbowWalk + r * elbowReach + Jit(fore, 2, 0.04, t);
        _local[fore] = Joint(elbow, 0, s * 0.35 * pronation.At(t));
    }

    private void Leg(double w, double squat, double phi, double s, int thigh, int shank, int foot)
    {
        var hip = w * (0.08 + 0.42 * Math.Sin(phi)) + 4.0 * squat;
        _local[thigh] = Joint(hip, -s * (0.04 + 0.03 * w * Math.Cos(phi)), s * 0.05);

        var swing = 0.5 + 0.5 * Math.Cos(phi + 0.4);
        var loading = 0.5 + 0.5 * Math.Cos(phi - 2.2);
        var knee = 0.06 + w * (1.0 * swing * swing * swing + 0.15 * loading * loading * loading * loading) + 7.0 * squat;
        _local[shank] = Joint(-knee, 0.02 * s * knee, s * 0.08 * knee);

        var ankle = (knee - hip) * (1 - 0.5 * w) + w * 0.15 * Math.Sin(phi + 0.3) - 0.04;
        _local[foot] = Joint(ankle, 0.04 * s * w * Math.Sin(phi), 0);
    }

    private double Jit(int segment, int axis, double amplitude, double t) => amplitude * _jitter[segment * 3 + axis].At(t);

    /// <summary>A joint rotation: flexion about Z (positive swings a limb forward), then abduction about
    /// the rotated X, then axial rotation about the segment's long axis Y. Radians.</summary>
    private static Quat Joint(double flex, double abd, double axial) =>
        Quat.FromAxisAngle(AxisZ, flex) * Quat.FromAxisAngle(AxisX, abd) * Quat.FromAxisAngle(AxisY, axial);

    private static double SmoothStep(double x)
    {
        var c = Math.Clamp(x, 0, 1);
        return c * c * (3 - 2 * c);
    }
}
