using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// Chooses |POINT:SCALE| for writing, in file units per step. For float storage it only sets the
/// residual resolution: the source file's scale (converted to the new unit) or 0.1 mm. For integer
/// storage it must also cover the largest coordinate in 16 bits: the source's integer scale when it
/// still does, otherwise the largest |coordinate| / 32000.
/// </summary>
internal static class C3dScaleChoice
{
    private const double DefaultStepMetres = 0.0001;
    private const double IntegerSteps = 32000;

    public static float Choose(Take take, C3dDocument? doc, LengthUnit unit, bool isFloat, string nameForErrors)
    {
        var metresPerUnit = LengthUnits.MetresPer(unit);
        var defaultScale = (float)(DefaultStepMetres / metresPerUnit);
        float? fromDoc = null;
        if (doc is not null)
        {
            var converted = (float)(Math.Abs(doc.Scale) * LengthUnits.MetresPer(doc.Unit) / metresPerUnit);
            if (converted > 0 && float.IsFinite(converted))
            {
                fromDoc = converted;
            }
        }
        if (isFloat)
        {
            return fromDoc ?? defaultScale;
        }
        double maxAbs = 0;
        foreach (var p in take.Positions)
        {
            if (p.IsValid)
            {
                maxAbs = Math.Max(maxAbs, Math.Max(Math.Abs(p.X), Math.Max(Math.Abs(p.Y), Math.Abs(p.Z))));
            }
        }
        maxAbs /= metresPerUnit;
        if (doc is { IsFloat: false } && fromDoc is float keep && maxAbs / keep <= short.MaxValue)
        {
            return keep;
        }
        if (maxAbs == 0)
        {
            return defaultScale;
        }
        var needed = (float)(maxAbs / IntegerSteps);
        if (!float.IsFinite(needed) || needed <= 0)
        {
            throw new Io.TakeFormatException(nameForErrors, "parameter POINT:SCALE", FormattableString.Invariant(
                $"coordinates up to {maxAbs} {LengthUnits.Symbol(unit)} cannot be stored as 16-bit integers"));
        }
        return needed;
    }
}
