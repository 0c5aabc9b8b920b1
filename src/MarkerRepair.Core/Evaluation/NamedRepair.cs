using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// A repair under evaluation: a name for the report's method column and the function. The function
/// receives a corrupted take it may modify or return, and must return a take with the same markers
/// (names, order) and frames; samples it cannot estimate stay missing (NaN).
/// </summary>
/// <param name="Name">Method name in the report, e.g. <c>realtime</c> or <c>offline</c>.</param>
/// <param name="Repair">The repair.</param>
public sealed record NamedRepair(string Name, Func<Take, Take> Repair);
