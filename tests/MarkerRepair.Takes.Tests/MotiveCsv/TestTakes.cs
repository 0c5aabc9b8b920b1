using System.Text;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

/// <summary>Synthetic takes and text helpers for the Motive CSV and TRC tests.</summary>
internal static class TestTakes
{
    /// <summary>A take of random positions (within +-3 m) with random gaps, optionally with a rigid
    /// body and a bone (with parent) carrying attached markers.</summary>
    public static Take Random(int frames, int markers, int seed, double gapFraction = 0.1, bool bodies = false, LengthUnit unit = LengthUnit.Millimetres)
    {
        var rng = new Random(seed);
        var names = new string[markers];
        for (var m = 0; m < markers; m++)
        {
            names[m] = m % 3 == 0 ? $"Unlabeled {1000 + m}" : $"Skel:M{m}";
        }
        var take = new Take(120, 7, names, frames) { SourceUnit = unit, UpAxis = UpAxis.Y, SourceFormat = "test" };
        for (var m = 0; m < markers; m++)
        {
            take.MarkerIds[m] = $"{m + 1}A2A8F98";
        }
        for (var i = 0; i < take.Positions.Length; i++)
        {
            if (rng.NextDouble() >= gapFraction)
            {
                take.Positions[i] = new Vec3(Coordinate(rng), Coordinate(rng), Coordinate(rng));
            }
        }
        if (bodies)
        {
            var rb = new RigidBodyTrack("RB1", "1", RigidBodyKind.RigidBody, frames) { HasMeanError = true };
            var bone = new RigidBodyTrack("Skel:Hip", "2", RigidBodyKind.Bone, frames) { Parent = "Skel:Root", HasMeanError = false };
            foreach (var body in (RigidBodyTrack[])[rb, bone])
            {
                for (var f = 0; f < frames; f++)
                {
                    if (rng.NextDouble() < gapFraction)
                    {
                        continue;
                    }
                    body.Positions[f] = new Vec3(Coordinate(rng), Coordinate(rng), Coordinate(rng));
                    body.Rotations[f] = new Quat(rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble() - 0.5, rng.NextDouble()).Normalized();
                    body.MeanErrorMetres[f] = body.HasMeanError ? (float)(rng.NextDouble() * 0.0005) : float.NaN;
                }
                for (var k = 0; k < 3; k++)
                {
                    var marker = new AttachedMarkerTrack(body.Kind == RigidBodyKind.Bone ? $"Skel:BM{k}" : $"RB1:Marker{k + 1}", $"{k + 10}", frames)
                    {
                        HasQuality = k != 1,
                    };
                    for (var f = 0; f < frames; f++)
                    {
                        if (rng.NextDouble() < gapFraction)
                        {
                            continue;
                        }
                        marker.Positions[f] = new Vec3(Coordinate(rng), Coordinate(rng), Coordinate(rng));
                        marker.Quality[f] = marker.HasQuality ? (float)rng.NextDouble() : float.NaN;
                    }
                    body.Markers.Add(marker);
                }
            }
            take.RigidBodies.Add(rb);
            take.RigidBodies.Add(bone);
        }
        return take;
    }

    private static double Coordinate(Random rng) => (rng.NextDouble() - 0.5) * 6.0;

    /// <summary>Bytes of a string in UTF-8, optionally with a BOM.</summary>
    public static MemoryStream Utf8(string text, bool bom = false)
    {
        var bytes = Encoding.UTF8.GetBytes(text);
        if (bom)
        {
            bytes = [0xEF, 0xBB, 0xBF, .. bytes];
        }
        return new MemoryStream(bytes);
    }

    /// <summary>The text a writer produced.</summary>
    public static string Text(Action<Stream> write)
    {
        using var ms = new MemoryStream();
        write(ms);
        return Encoding.UTF8.GetString(ms.ToArray());
    }

    /// <summary>Asserts two takes hold the same markers, ids and samples, positions within <paramref name="toleranceMetres"/>.</summary>
    public static void AssertSameMarkers(Take expected, Take actual, double toleranceMetres)
    {
        Assert.Equal(expected.FrameCount, actual.FrameCount);
        Assert.Equal(expected.FirstFrame, actual.FirstFrame);
        Assert.Equal(expected.MarkerNames, actual.MarkerNames);
        for (var i = 0; i < expected.Positions.Length; i++)
        {
            AssertClose(expected.Positions[i], actual.Positions[i], toleranceMetres, i);
        }
    }

    /// <summary>Asserts two samples are both missing or within tolerance per component.</summary>
    public static void AssertClose(Vec3 expected, Vec3 actual, double tolerance, int index)
    {
        Assert.True(expected.IsValid == actual.IsValid, $"sample {index}: expected {(expected.IsValid ? "present" : "missing")}, got {actual}");
        if (expected.IsValid)
        {
            Assert.True(Math.Abs(expected.X - actual.X) <= tolerance && Math.Abs(expected.Y - actual.Y) <= tolerance && Math.Abs(expected.Z - actual.Z) <= tolerance,
                $"sample {index}: expected {expected}, got {actual}");
        }
    }
}
