using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Tests.Rigid;

namespace MarkerRepair.Core.Tests.Model;

/// <summary>
/// A test-only articulated figure with ground truth: 13 rigid segments in a human-like tree, three or
/// four markers each (41 in all), joints rotating smoothly about all axes, the root walking and
/// turning. Each segment's frame has its origin at its proximal joint.
/// </summary>
internal sealed class ArticulatedFigure
{
    // name, parent, joint offset in the parent's frame (metres), marker count
    private static readonly (string Name, int Parent, Vec3 Offset, int Markers)[] Layout =
    [
        ("Pelvis", -1, new Vec3(0, 0, 0), 4),
        ("Torso", 0, new Vec3(0, 0.10, 0), 4),
        ("Head", 1, new Vec3(0, 0.45, 0), 3),
        ("LUArm", 1, new Vec3(0.18, 0.40, 0), 3),
        ("LFArm", 3, new Vec3(0, -0.30, 0), 3),
        ("RUArm", 1, new Vec3(-0.18, 0.40, 0), 3),
        ("RFArm", 5, new Vec3(0, -0.30, 0), 3),
        ("LThigh", 0, new Vec3(0.10, -0.05, 0), 3),
        ("LShank", 7, new Vec3(0, -0.42, 0), 3),
        ("LFoot", 8, new Vec3(0, -0.42, 0), 3),
        ("RThigh", 0, new Vec3(-0.10, -0.05, 0), 3),
        ("RShank", 10, new Vec3(0, -0.42, 0), 3),
        ("RFoot", 11, new Vec3(0, -0.42, 0), 3),
    ];

    private readonly Vec3[][] _markerLocal;
    private readonly double[][] _freq;
    private readonly double[][] _phase;
    private readonly double[] _amplitude;

    public ArticulatedFigure(int seed)
    {
        var rng = new Random(seed);
        SegmentCount = Layout.Length;
        _markerLocal = new Vec3[SegmentCount][];
        _freq = new double[SegmentCount][];
        _phase = new double[SegmentCount][];
        _amplitude = new double[SegmentCount];
        var names = new List<string>();
        var segmentOfMarker = new List<int>();
        for (var s = 0; s < SegmentCount; s++)
        {
            var (name, _, _, count) = Layout[s];
            var extent = Extent(s);
            var length = extent.Length;
            var dir = extent / length;
            var side = Math.Abs(dir.Y) > 0.9 ? new Vec3(1, 0, 0) : new Vec3(0, 1, 0);
            var u = Vec3.Cross(dir, side).Normalized();
            var v = Vec3.Cross(dir, u);
            _markerLocal[s] = new Vec3[count];
            for (var m = 0; m < count; m++)
            {
                // Spread along the bone and around it, so that no segment's markers are collinear.
                var along = length * (0.2 + 0.6 * m / Math.Max(1, count - 1));
                var angle = 2 * Math.PI * m / count + rng.NextDouble() * 0.5;
                var radius = 0.04 + 0.03 * rng.NextDouble();
                _markerLocal[s][m] = dir * along + u * (radius * Math.Cos(angle)) + v * (radius * Math.Sin(angle));
                names.Add(name + (m + 1).ToString(System.Globalization.CultureInfo.InvariantCulture));
                segmentOfMarker.Add(s);
            }
            _freq[s] = [0.2 + 0.5 * rng.NextDouble(), 0.2 + 0.5 * rng.NextDouble(), 0.2 + 0.5 * rng.NextDouble(), 0.7 + 0.6 * rng.NextDouble()];
            _phase[s] = [rng.NextDouble() * 6.3, rng.NextDouble() * 6.3, rng.NextDouble() * 6.3, rng.NextDouble() * 6.3];
            _amplitude[s] = s == 0 ? 0.25 : 0.55;
        }
        MarkerNames = names;
        SegmentOfMarker = [.. segmentOfMarker];
    }

    public int SegmentCount { get; }

    public IReadOnlyList<string> MarkerNames { get; }

    public int[] SegmentOfMarker { get; }

    public static string SegmentName(int s) => Layout[s].Name;

    public static int Parent(int s) => Layout[s].Parent;

    public Vec3 MarkerLocal(int s, int m) => _markerLocal[s][m];

    public int MarkerCountOf(int s) => _markerLocal[s].Length;

    /// <summary>Joint of segment s to its parent, in the parent's frame (= the segment's origin).</summary>
    public static Vec3 JointOffset(int s) => Layout[s].Offset;

    /// <summary>Pose of every segment at time t (seconds).</summary>
    public void Poses(double t, Span<RigidTransform> poses)
    {
        for (var s = 0; s < SegmentCount; s++)
        {
            var f = _freq[s];
            var p = _phase[s];
            var a = _amplitude[s];
            var rotvec = new Vec3(a * Math.Sin(2 * Math.PI * f[0] * t + p[0]), a * Math.Sin(2 * Math.PI * f[1] * t + p[1]), a * Math.Sin(2 * Math.PI * f[2] * t + p[2]));
            var local = Quat.FromAxisAngle(rotvec, rotvec.Length);
            if (rotvec.Length == 0)
            {
                local = Quat.Identity;
            }
            var parent = Layout[s].Parent;
            if (parent < 0)
            {
                // Walk on a circle of radius 1.5 m, turning, at pelvis height 1 m (Y up).
                var heading = 0.3 * t;
                var position = new Vec3(1.5 * Math.Cos(heading), 1.0 + 0.03 * Math.Sin(2 * Math.PI * f[3] * t), 1.5 * Math.Sin(heading));
                poses[s] = new RigidTransform(Quat.FromAxisAngle(new Vec3(0, 1, 0), -heading) * local, position);
            }
            else
            {
                var pp = poses[parent];
                poses[s] = new RigidTransform(pp.Rotation * local, pp.Apply(Layout[s].Offset));
            }
        }
    }

    /// <summary>
    /// A take: <paramref name="seconds"/> at <paramref name="rateHz"/>, Gaussian noise of
    /// <paramref name="noiseSdMetres"/> per axis, and each marker missing in random gaps covering about
    /// <paramref name="gapFraction"/> of its samples.
    /// </summary>
    public Take MakeTake(double seconds, double rateHz, double noiseSdMetres, double gapFraction, int seed)
    {
        var frames = (int)Math.Round(seconds * rateHz);
        var take = new Take(rateHz, 1, MarkerNames, frames);
        var rng = new Random(seed);
        var poses = new RigidTransform[SegmentCount];
        for (var f = 0; f < frames; f++)
        {
            Poses(f / rateHz, poses);
            var k = 0;
            for (var s = 0; s < SegmentCount; s++)
            {
                for (var m = 0; m < _markerLocal[s].Length; m++)
                {
                    var p = poses[s].Apply(_markerLocal[s][m]);
                    if (noiseSdMetres > 0)
                    {
                        p += RandomGeometry.Gaussian(rng, noiseSdMetres);
                    }
                    take.Set(f, k++, p);
                }
            }
        }
        if (gapFraction > 0)
        {
            for (var i = 0; i < take.MarkerCount; i++)
            {
                var hidden = 0;
                while (hidden < gapFraction * frames)
                {
                    var length = 5 + rng.Next(60);
                    var start = rng.Next(frames);
                    for (var f = start; f < Math.Min(frames, start + length); f++)
                    {
                        take.Set(f, i, Vec3.Missing);
                    }
                    hidden += length;
                }
            }
        }
        return take;
    }

    /// <summary>Where the segment extends from its origin: toward its first child, else away from its parent.</summary>
    private static Vec3 Extent(int s)
    {
        for (var c = 0; c < Layout.Length; c++)
        {
            if (Layout[c].Parent == s && Layout[c].Offset.Length > 0.2)
            {
                return Layout[c].Offset;
            }
        }
        var up = Layout[s].Offset;
        return up.Length > 0.2 ? up.Normalized() * 0.2 : new Vec3(0, 0.2, 0);
    }
}
