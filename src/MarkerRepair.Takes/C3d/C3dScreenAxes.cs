using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>POINT:X_SCREEN / Y_SCREEN: the lab axes shown along the screen's X and Y (up) axes.</summary>
internal static class C3dScreenAxes
{
    /// <summary>The up axis POINT:Y_SCREEN states (+Z or +Y), else <see cref="UpAxis.Unknown"/>.</summary>
    public static UpAxis UpAxisOf(C3dParameter? yScreen)
    {
        var y = yScreen?.GetText().Trim().ToUpperInvariant();
        return y switch
        {
            "+Z" or "Z" => UpAxis.Z,
            "+Y" or "Y" => UpAxis.Y,
            _ => UpAxis.Unknown,
        };
    }

    /// <summary>The Y_SCREEN text for an up axis.</summary>
    public static string YScreen(UpAxis up) => up == UpAxis.Z ? "+Z" : "+Y";
}
