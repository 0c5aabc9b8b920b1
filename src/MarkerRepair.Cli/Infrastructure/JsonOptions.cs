using System.Text.Json;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>Shared JSON settings for reports.</summary>
internal static class JsonOptions
{
    public static readonly JsonSerializerOptions Indented = new()
    {
        WriteIndented = true,
        NumberHandling = System.Text.Json.Serialization.JsonNumberHandling.AllowNamedFloatingPointLiterals,
    };
}
