using System.Diagnostics;

namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>Polling waits with a deadline, so loopback tests end by themselves.</summary>
internal static class Wait
{
    /// <summary>Polls <paramref name="condition"/> every 5 ms until true or <paramref name="timeout"/>; returns whether it became true.</summary>
    public static bool Until(Func<bool> condition, TimeSpan timeout)
    {
        var sw = Stopwatch.StartNew();
        while (sw.Elapsed < timeout)
        {
            if (condition())
            {
                return true;
            }
            Thread.Sleep(5);
        }
        return condition();
    }

    /// <summary>Like <see cref="Until"/>, and fails the test with <paramref name="what"/> when it times out.</summary>
    public static TimeSpan For(Func<bool> condition, TimeSpan timeout, string what)
    {
        var sw = Stopwatch.StartNew();
        Assert.True(Until(condition, timeout), $"timed out after {timeout.TotalSeconds:0.0} s waiting for: {what}");
        return sw.Elapsed;
    }
}
