using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Io.Text;

/// <summary>Exact unit factors for text readers and writers: a value in the file is
/// <c>metres * UnitsPerMetre</c>. Dividing by 1000 (not multiplying by 0.001) keeps millimetre text
/// such as 2659.741943 closest to its true value in metres.</summary>
internal static class UnitScale
{
    /// <summary>How many file units make a metre: 1, 100 or 1000.</summary>
    public static double UnitsPerMetre(LengthUnit unit) => LengthUnits.UnitsPerMetre(unit);

    /// <summary>Decimals written for lengths in <paramref name="unit"/>: nanometre resolution in every unit
    /// (6 in mm as Motive writes, 7 in cm, 9 in m), so a float32 C3D value survives a text round trip.</summary>
    public static int LengthDecimals(LengthUnit unit) => unit switch
    {
        LengthUnit.Metres => 9,
        LengthUnit.Centimetres => 7,
        LengthUnit.Millimetres => 6,
        _ => throw new ArgumentOutOfRangeException(nameof(unit), unit, "unknown length unit"),
    };

    /// <summary><see cref="LengthDecimals(LengthUnit)"/> for a unit given by its <see cref="UnitsPerMetre"/> scale.</summary>
    public static int LengthDecimals(double unitsPerMetre) => unitsPerMetre >= 1000 ? 6 : unitsPerMetre >= 100 ? 7 : 9;
}
