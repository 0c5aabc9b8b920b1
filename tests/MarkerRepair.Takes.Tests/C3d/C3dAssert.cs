using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Comparisons of takes to a storage precision.</summary>
internal static class C3dAssert
{
    /// <summary>Same frames, markers and missing pattern; every present coordinate equal once both are
    /// expressed in <paramref name="unit"/> and rounded to float32 (float storage is exact at float32).</summary>
    public static void EqualAtFloat32(Take expected, Take actual, LengthUnit unit)
    {
        SameShape(expected, actual);
        var mpu = LengthUnits.MetresPer(unit);
        for (var i = 0; i < expected.Positions.Length; i++)
        {
            var e = expected.Positions[i];
            var a = actual.Positions[i];
            Assert.True(e.IsValid == a.IsValid, $"sample {i}: present {e.IsValid} became {a.IsValid}");
            if (!e.IsValid)
            {
                continue;
            }
            for (var axis = 0; axis < 3; axis++)
            {
                var ef = (float)(e[axis] / mpu);
                var af = (float)(a[axis] / mpu);
                if (ef != af)
                {
                    Assert.Fail($"sample {i} axis {axis}: {ef} became {af}");
                }
            }
        }
    }

    /// <summary>Same shape and missing pattern; present coordinates within <paramref name="toleranceMetres"/>.</summary>
    public static void EqualWithin(Take expected, Take actual, double toleranceMetres)
    {
        SameShape(expected, actual);
        for (var i = 0; i < expected.Positions.Length; i++)
        {
            var e = expected.Positions[i];
            var a = actual.Positions[i];
            Assert.True(e.IsValid == a.IsValid, $"sample {i}: present {e.IsValid} became {a.IsValid}");
            if (!e.IsValid)
            {
                continue;
            }
            for (var axis = 0; axis < 3; axis++)
            {
                var d = Math.Abs(e[axis] - a[axis]);
                if (d > toleranceMetres)
                {
                    Assert.Fail($"sample {i} axis {axis}: {e[axis]} became {a[axis]} (|d| = {d} > {toleranceMetres})");
                }
            }
        }
    }

    public static void SameShape(Take expected, Take actual)
    {
        Assert.Equal(expected.FrameCount, actual.FrameCount);
        Assert.Equal(expected.FirstFrame, actual.FirstFrame);
        Assert.Equal(expected.FrameRateHz, actual.FrameRateHz, 4);
        Assert.Equal(expected.MarkerNames, actual.MarkerNames);
    }
}
