using Spectre.Console;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>Shows a spinner or a progress bar on an interactive terminal while work runs; silent otherwise.</summary>
internal static class Busy
{
    /// <summary>Runs <paramref name="work"/> under a spinner labelled <paramref name="label"/>.</summary>
    public static T Run<T>(CliConsole console, string label, Func<T> work)
    {
        if (!console.Interactive)
        {
            return work();
        }
        var ansi = AnsiConsole.Create(new AnsiConsoleSettings { Out = new AnsiConsoleOutput(Console.Error) });
        return ansi.Status().Spinner(Spinner.Known.Dots).Start(Markup.Escape(label), _ => work());
    }

    /// <summary>Runs <paramref name="work"/> with a progress bar fed through the <see cref="IProgress{T}"/> (0..1).</summary>
    public static T RunWithProgress<T>(CliConsole console, string label, Func<IProgress<double>?, T> work)
    {
        if (!console.Interactive)
        {
            return work(null);
        }
        var ansi = AnsiConsole.Create(new AnsiConsoleSettings { Out = new AnsiConsoleOutput(Console.Error) });
        T result = default!;
        ansi.Progress()
            .AutoClear(true)
            .Columns(new TaskDescriptionColumn(), new ProgressBarColumn(), new PercentageColumn(), new RemainingTimeColumn())
            .Start(ctx =>
            {
                var task = ctx.AddTask(Markup.Escape(label), maxValue: 1.0);
                var progress = new SyncProgress(v => task.Value = Math.Clamp(v, 0, 1));
                result = work(progress);
                task.Value = 1.0;
            });
        return result;
    }

    /// <summary>An IProgress that reports on the calling thread (Progress&lt;T&gt; posts to a sync context).</summary>
    private sealed class SyncProgress(Action<double> report) : IProgress<double>
    {
        public void Report(double value) => report(value);
    }
}
