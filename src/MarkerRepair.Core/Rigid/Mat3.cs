using MarkerRepair.Core.Geometry;

namespace MarkerRepair.Core.Rigid;

/// <summary>A 3x3 matrix, row-major, for rotations and scatter matrices. Immutable value.</summary>
internal readonly record struct Mat3(
    double M11, double M12, double M13,
    double M21, double M22, double M23,
    double M31, double M32, double M33)
{
    public static readonly Mat3 Identity = new(1, 0, 0, 0, 1, 0, 0, 0, 1);

    /// <summary>The rotation matrix of a unit quaternion (v' = R v).</summary>
    public static Mat3 FromQuat(Quat q)
    {
        double x = q.X, y = q.Y, z = q.Z, w = q.W;
        return new Mat3(
            1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y));
    }

    public Mat3 Transpose() => new(M11, M21, M31, M12, M22, M32, M13, M23, M33);

    public Vec3 Multiply(Vec3 v) => new(
        M11 * v.X + M12 * v.Y + M13 * v.Z,
        M21 * v.X + M22 * v.Y + M23 * v.Z,
        M31 * v.X + M32 * v.Y + M33 * v.Z);

    /// <summary>Element by row and column 0..2.</summary>
    public double this[int row, int column] => (row * 3 + column) switch
    {
        0 => M11,
        1 => M12,
        2 => M13,
        3 => M21,
        4 => M22,
        5 => M23,
        6 => M31,
        7 => M32,
        8 => M33,
        _ => throw new ArgumentOutOfRangeException(nameof(row)),
    };
}
