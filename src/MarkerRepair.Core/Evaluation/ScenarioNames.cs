using System.Diagnostics.CodeAnalysis;

namespace MarkerRepair.Core.Evaluation;

/// <summary>The lower-case names of the scenarios as the CLI and the JSON report spell them:
/// single, segment, multi, spike, swap.</summary>
public static class ScenarioNames
{
    /// <summary>Every scenario, in report order.</summary>
    public static IReadOnlyList<Scenario> All { get; } = [Scenario.Single, Scenario.Segment, Scenario.Multi, Scenario.Spike, Scenario.Swap];

    /// <summary>The name of a scenario (single, segment, multi, spike, swap).</summary>
    public static string Name(Scenario scenario) => scenario switch
    {
        Scenario.Single => "single",
        Scenario.Segment => "segment",
        Scenario.Multi => "multi",
        Scenario.Spike => "spike",
        Scenario.Swap => "swap",
        _ => throw new ArgumentOutOfRangeException(nameof(scenario), scenario, "unknown scenario"),
    };

    /// <summary>Parses a scenario name (case-insensitive, surrounding blanks ignored).</summary>
    public static bool TryParse([NotNullWhen(true)] string? text, out Scenario scenario)
    {
        foreach (var s in All)
        {
            if (string.Equals(text?.Trim(), Name(s), StringComparison.OrdinalIgnoreCase))
            {
                scenario = s;
                return true;
            }
        }
        scenario = Scenario.Single;
        return false;
    }

    /// <summary>True for the scenarios that hide samples for a gap length (single, segment, multi).</summary>
    public static bool IsGap(Scenario scenario) => scenario is Scenario.Single or Scenario.Segment or Scenario.Multi;
}
