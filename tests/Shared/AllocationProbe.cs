// Linked into every test project. Measures the managed bytes a body allocates, robust to the runtime's own.
namespace MarkerRepair.Tests;

/// <summary>
/// Measures what a test body allocates on the current thread, for "allocates nothing" tests.
/// </summary>
/// <remarks>
/// A single measurement (<see cref="GC.GetAllocatedBytesForCurrentThread"/> before and after one run) fails now
/// and then on a loaded machine: the runtime itself occasionally allocates on the test's thread, e.g. a late
/// tiered-compilation rejit or on-stack replacement of a loop (about 4 KB; a run once measured 3992 bytes).
/// So the body first runs <c>warmUps</c> times, enough to get past tiered compilation, type loading and
/// static initialisation, and is then measured <c>runs</c> times, returning the least. A stray allocation of the
/// runtime's only ever adds to one run; an allocation of the code under test happens in every run, so the least
/// still shows it and a real regression still fails the test.
/// <para>
/// The body must be repeatable: each run must do the same work (advance frame counters inside it; reset or
/// prepare state outside the measured call). Create the delegate (and whatever it captures) before calling:
/// invoking a delegate allocates nothing, and nothing else in the measured region here allocates either.
/// </para>
/// </remarks>
internal static class AllocationProbe
{
    /// <summary>
    /// Runs <paramref name="body"/> <paramref name="warmUps"/> times unmeasured, then <paramref name="runs"/> times
    /// measured, and returns the least number of bytes one measured run allocated on the current thread.
    /// </summary>
    /// <param name="body">The code to measure; it must do the same work on every call.</param>
    /// <param name="warmUps">Unmeasured calls first (0 or more): at least 4 for a long body, 30 or more for a tiny one.</param>
    /// <param name="runs">Measured calls (1 or more).</param>
    /// <returns>The least bytes allocated by one measured call.</returns>
    public static long Least(Action body, int warmUps = 4, int runs = 3)
    {
        ArgumentNullException.ThrowIfNull(body);
        ArgumentOutOfRangeException.ThrowIfNegative(warmUps);
        ArgumentOutOfRangeException.ThrowIfLessThan(runs, 1);
        for (var i = 0; i < warmUps; i++)
        {
            body();
        }
        var least = long.MaxValue;
        for (var r = 0; r < runs; r++)
        {
            var before = GC.GetAllocatedBytesForCurrentThread();
            body();
            var allocated = GC.GetAllocatedBytesForCurrentThread() - before;
            if (allocated < least)
            {
                least = allocated;
            }
        }
        return least;
    }
}
