using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>Random rotations, vectors and point sets for the rigid-body tests.</summary>
internal static class RandomGeometry
{
    /// <summary>A uniformly distributed unit quaternion (Shoemake).</summary>
    public static Quat UnitQuaternion(Random rng)
    {
        var u1 = rng.NextDouble();
        var u2 = rng.NextDouble() * 2 * Math.PI;
        var u3 = rng.NextDouble() * 2 * Math.PI;
        var a = Math.Sqrt(1 - u1);
        var b = Math.Sqrt(u1);
        return new Quat(a * Math.Sin(u2), a * Math.Cos(u2), b * Math.Sin(u3), b * Math.Cos(u3));
    }

    public static Vec3 Vector(Random rng, double scale) =>
        new((rng.NextDouble() * 2 - 1) * scale, (rng.NextDouble() * 2 - 1) * scale, (rng.NextDouble() * 2 - 1) * scale);

    public static Vec3 Gaussian(Random rng, double sd) => new(Normal(rng) * sd, Normal(rng) * sd, Normal(rng) * sd);

    public static double Normal(Random rng)
    {
        var u1 = 1.0 - rng.NextDouble();
        var u2 = rng.NextDouble();
        return Math.Sqrt(-2 * Math.Log(u1)) * Math.Cos(2 * Math.PI * u2);
    }

    /// <summary>Angle between two rotations, radians.</summary>
    public static double Angle(Quat a, Quat b)
    {
        // The relative rotation a^-1 b; atan2 keeps precision near zero (acos does not).
        var r = a.Conjugate() * b;
        var v = Math.Sqrt(r.X * r.X + r.Y * r.Y + r.Z * r.Z);
        return 2 * Math.Atan2(v, Math.Abs(r.W));
    }

    /// <summary>n points in a box of half-size <paramref name="scale"/>, spread out enough not to be collinear.</summary>
    public static Vec3[] PointSet(Random rng, int n, double scale)
    {
        while (true)
        {
            var pts = new Vec3[n];
            for (var i = 0; i < n; i++)
            {
                pts[i] = Vector(rng, scale);
            }
            // Reject sets too close to a line: smallest distance of a point to the line of the two farthest.
            var best = 0.0;
            for (var i = 2; i < n; i++)
            {
                var axis = (pts[1] - pts[0]).Normalized();
                var off = pts[i] - pts[0];
                var perp = (off - Vec3.Dot(off, axis) * axis).Length;
                best = Math.Max(best, perp);
            }
            if (best > 0.2 * scale)
            {
                return pts;
            }
        }
    }
}
