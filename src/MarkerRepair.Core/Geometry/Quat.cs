using System.Runtime.CompilerServices;

namespace MarkerRepair.Core.Geometry;

/// <summary>
/// A rotation as a unit quaternion, components in Motive's order X, Y, Z, W (W is the scalar part).
/// Rotates vectors in a right-handed frame. A missing orientation has NaN components. Immutable.
/// </summary>
public readonly record struct Quat(double X, double Y, double Z, double W)
{
    /// <summary>No rotation.</summary>
    public static readonly Quat Identity = new(0, 0, 0, 1);

    /// <summary>The missing orientation (all NaN).</summary>
    public static readonly Quat Missing = new(double.NaN, double.NaN, double.NaN, double.NaN);

    /// <summary>True when every component is finite.</summary>
    public bool IsValid
    {
        [MethodImpl(MethodImplOptions.AggressiveInlining)]
        get => double.IsFinite(X) && double.IsFinite(Y) && double.IsFinite(Z) && double.IsFinite(W);
    }

    /// <summary>Hamilton product: applying <paramref name="b"/> first, then <paramref name="a"/>.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public static Quat operator *(Quat a, Quat b) => new(
        a.W * b.X + a.X * b.W + a.Y * b.Z - a.Z * b.Y,
        a.W * b.Y - a.X * b.Z + a.Y * b.W + a.Z * b.X,
        a.W * b.Z + a.X * b.Y - a.Y * b.X + a.Z * b.W,
        a.W * b.W - a.X * b.X - a.Y * b.Y - a.Z * b.Z);

    /// <summary>Named alternative to the * operator.</summary>
    public static Quat Multiply(Quat a, Quat b) => a * b;

    /// <summary>The inverse rotation of a unit quaternion.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public Quat Conjugate() => new(-X, -Y, -Z, W);

    /// <summary>The 4-vector dot product of two quaternions (cosine of half the angle between unit rotations).</summary>
    public static double Dot(Quat a, Quat b) => a.X * b.X + a.Y * b.Y + a.Z * b.Z + a.W * b.W;

    /// <summary>This quaternion or its negation (the same rotation), whichever is on <paramref name="reference"/>'s
    /// side (<c>dot &gt;= 0</c>): what averaging and exporting rotations over time need.</summary>
    public Quat NearestTo(Quat reference) => Dot(this, reference) < 0 ? new Quat(-X, -Y, -Z, -W) : this;

    /// <summary>This quaternion scaled to unit norm.</summary>
    public Quat Normalized()
    {
        var n = Math.Sqrt(X * X + Y * Y + Z * Z + W * W);
        return n > 0 ? new Quat(X / n, Y / n, Z / n, W / n) : Identity;
    }

    /// <summary>Rotates a vector.</summary>
    [MethodImpl(MethodImplOptions.AggressiveInlining)]
    public Vec3 Rotate(Vec3 v)
    {
        // v' = v + 2w (q x v) + 2 q x (q x v)
        var q = new Vec3(X, Y, Z);
        var t = 2.0 * Vec3.Cross(q, v);
        return v + W * t + Vec3.Cross(q, t);
    }

    /// <summary>Rotation of <paramref name="angleRadians"/> about a unit <paramref name="axis"/>.</summary>
    public static Quat FromAxisAngle(Vec3 axis, double angleRadians)
    {
        var a = axis.Normalized();
        var s = Math.Sin(angleRadians / 2);
        return new Quat(a.X * s, a.Y * s, a.Z * s, Math.Cos(angleRadians / 2));
    }
}
