using System.Globalization;

namespace MarkerRepair.Core.Takes;

/// <summary>Conversions between <see cref="LengthUnit"/> and metres, and the unit names files use.</summary>
public static class LengthUnits
{
    /// <summary>How many metres one unit is.</summary>
    public static double MetresPer(LengthUnit unit) => unit switch
    {
        LengthUnit.Metres => 1.0,
        LengthUnit.Millimetres => 0.001,
        LengthUnit.Centimetres => 0.01,
        _ => throw new ArgumentOutOfRangeException(nameof(unit)),
    };

    /// <summary>How many units make one metre: 1, 100 or 1000 (exact, unlike 1 / <see cref="MetresPer"/>).</summary>
    public static double UnitsPerMetre(LengthUnit unit) => unit switch
    {
        LengthUnit.Metres => 1.0,
        LengthUnit.Millimetres => 1000.0,
        LengthUnit.Centimetres => 100.0,
        _ => throw new ArgumentOutOfRangeException(nameof(unit)),
    };

    /// <summary>Parses the unit names seen in C3D POINT:UNITS, Motive CSV "Length Units" and TRC "Units":
    /// m, mm, cm, Meters, Millimeters, Centimeters (any case, British spellings too).</summary>
    public static bool TryParse(string? text, out LengthUnit unit)
    {
        switch ((text ?? string.Empty).Trim().ToLower(CultureInfo.InvariantCulture))
        {
            case "m":
            case "meter":
            case "meters":
            case "metre":
            case "metres":
                unit = LengthUnit.Metres;
                return true;
            case "mm":
            case "millimeter":
            case "millimeters":
            case "millimetre":
            case "millimetres":
                unit = LengthUnit.Millimetres;
                return true;
            case "cm":
            case "centimeter":
            case "centimeters":
            case "centimetre":
            case "centimetres":
                unit = LengthUnit.Centimetres;
                return true;
            default:
                unit = LengthUnit.Metres;
                return false;
        }
    }

    /// <summary>The short symbol: m, mm or cm (C3D, TRC).</summary>
    public static string Symbol(LengthUnit unit) => unit switch
    {
        LengthUnit.Metres => "m",
        LengthUnit.Millimetres => "mm",
        LengthUnit.Centimetres => "cm",
        _ => throw new ArgumentOutOfRangeException(nameof(unit)),
    };

    /// <summary>Motive CSV's spelling: Meters, Millimeters or Centimeters.</summary>
    public static string MotiveName(LengthUnit unit) => unit switch
    {
        LengthUnit.Metres => "Meters",
        LengthUnit.Millimetres => "Millimeters",
        LengthUnit.Centimetres => "Centimeters",
        _ => throw new ArgumentOutOfRangeException(nameof(unit)),
    };
}
