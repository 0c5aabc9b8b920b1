using System.CommandLine;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>The <c>--units mm|m|cm</c> option shared by the verbs that write takes.</summary>
internal static class UnitsOption
{
    public static Option<string?> Create()
    {
        var option = new Option<string?>("--units")
        {
            Description = "Length unit of the written file: mm, m or cm (default: the input's unit).",
            HelpName = "mm|m|cm",
        };
        option.AcceptOnlyFromAmong("mm", "m", "cm");
        return option;
    }

    public static LengthUnit? Parse(string? text)
    {
        if (text is null)
        {
            return null;
        }
        return LengthUnits.TryParse(text, out var unit) ? unit : throw new UsageException($"--units: '{text}' is not mm, m or cm");
    }
}
