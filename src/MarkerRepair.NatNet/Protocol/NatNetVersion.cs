using System.Globalization;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// A NatNet bitstream version (major.minor.build.revision), negotiated once per connection (from the
/// server's <see cref="ServerInfoMessage"/>) and passed to every reader and writer. Comparisons use
/// all four parts; layout decisions use <see cref="IsAtLeast(int, int)"/>. Immutable; thread-safe.
/// </summary>
public readonly struct NatNetVersion : IEquatable<NatNetVersion>, IComparable<NatNetVersion>
{
    private readonly uint _packed;

    /// <summary>Creates a version from its four parts.</summary>
    public NatNetVersion(byte major, byte minor, byte build = 0, byte revision = 0)
    {
        _packed = ((uint)major << 24) | ((uint)minor << 16) | ((uint)build << 8) | revision;
    }

    /// <summary>NatNet 2.5 (Motive 1.5).</summary>
    public static NatNetVersion V2_5 => new(2, 5);

    /// <summary>NatNet 2.7 (Motive 1.7): double timestamp, frame params, end-of-data tag.</summary>
    public static NatNetVersion V2_7 => new(2, 7);

    /// <summary>NatNet 2.9 (Motive 1.9): force plates in the frame.</summary>
    public static NatNetVersion V2_9 => new(2, 9);

    /// <summary>NatNet 3.0 (Motive 2.0/2.1): slim rigid bodies, residuals, high-resolution stamps.</summary>
    public static NatNetVersion V3_0 => new(3, 0);

    /// <summary>NatNet 3.1 (Motive 2.1+).</summary>
    public static NatNetVersion V3_1 => new(3, 1);

    /// <summary>NatNet 4.0 (Motive 3.0): rigid-body marker names in model definitions.</summary>
    public static NatNetVersion V4_0 => new(4, 0);

    /// <summary>NatNet 4.1 (Motive 3.1): assets, per-section byte counts, precision timestamp.</summary>
    public static NatNetVersion V4_1 => new(4, 1);

    /// <summary>NatNet 4.2: rigid-body rotation offsets in model definitions.</summary>
    public static NatNetVersion V4_2 => new(4, 2);

    /// <summary>The newest layout this codec writes.</summary>
    public static NatNetVersion Latest => V4_2;

    /// <summary>The oldest layout this codec reads and writes.</summary>
    public static NatNetVersion Oldest => new(2, 0);

    /// <summary>Major version.</summary>
    public byte Major => (byte)(_packed >> 24);

    /// <summary>Minor version.</summary>
    public byte Minor => (byte)(_packed >> 16);

    /// <summary>Build number.</summary>
    public byte Build => (byte)(_packed >> 8);

    /// <summary>Revision number.</summary>
    public byte Revision => (byte)_packed;

    /// <summary>True for 0.0.0.0 (never negotiated).</summary>
    public bool IsUnknown => _packed == 0;

    /// <summary>True when this codec has a layout for the version (2.0 up to any 4.x).</summary>
    public bool IsSupported => Major is >= 2 and <= 4;

    /// <summary>True when this version is major.minor or later (build and revision ignored).</summary>
    public bool IsAtLeast(int major, int minor) => (_packed >> 16) >= (((uint)major << 8) | (uint)minor);

    /// <summary>The version as major.minor with build and revision zero.</summary>
    public NatNetVersion MajorMinor => new(Major, Minor);

    /// <summary>Parses "4.1", "4.1.0" or "4.1.0.0" (invariant culture).</summary>
    public static bool TryParse(string? text, out NatNetVersion version)
    {
        version = default;
        if (string.IsNullOrWhiteSpace(text))
        {
            return false;
        }
        var parts = text.Trim().Split('.');
        if (parts.Length is < 2 or > 4)
        {
            return false;
        }
        Span<byte> values = stackalloc byte[4];
        for (var i = 0; i < parts.Length; i++)
        {
            if (!byte.TryParse(parts[i], NumberStyles.None, CultureInfo.InvariantCulture, out values[i]))
            {
                return false;
            }
        }
        version = new NatNetVersion(values[0], values[1], values[2], values[3]);
        return true;
    }

    /// <summary>Parses like <see cref="TryParse"/>; throws <see cref="FormatException"/> naming the text otherwise.</summary>
    public static NatNetVersion Parse(string text) =>
        TryParse(text, out var v) ? v : throw new FormatException($"not a NatNet version (expected e.g. 4.1): '{text}'");

    /// <summary>The four bytes as sent on the wire (major first).</summary>
    public void CopyTo(Span<byte> destination)
    {
        destination[0] = Major;
        destination[1] = Minor;
        destination[2] = Build;
        destination[3] = Revision;
    }

    /// <summary>Reads the four wire bytes (major first).</summary>
    public static NatNetVersion FromBytes(ReadOnlySpan<byte> source) => new(source[0], source[1], source[2], source[3]);

    /// <inheritdoc />
    public bool Equals(NatNetVersion other) => _packed == other._packed;

    /// <inheritdoc />
    public override bool Equals(object? obj) => obj is NatNetVersion v && Equals(v);

    /// <inheritdoc />
    public override int GetHashCode() => (int)_packed;

    /// <inheritdoc />
    public int CompareTo(NatNetVersion other) => _packed.CompareTo(other._packed);

    /// <summary>"major.minor.build.revision".</summary>
    public override string ToString() => string.Create(CultureInfo.InvariantCulture, $"{Major}.{Minor}.{Build}.{Revision}");

    public static bool operator ==(NatNetVersion left, NatNetVersion right) => left.Equals(right);
    public static bool operator !=(NatNetVersion left, NatNetVersion right) => !left.Equals(right);
    public static bool operator <(NatNetVersion left, NatNetVersion right) => left._packed < right._packed;
    public static bool operator >(NatNetVersion left, NatNetVersion right) => left._packed > right._packed;
    public static bool operator <=(NatNetVersion left, NatNetVersion right) => left._packed <= right._packed;
    public static bool operator >=(NatNetVersion left, NatNetVersion right) => left._packed >= right._packed;
}
