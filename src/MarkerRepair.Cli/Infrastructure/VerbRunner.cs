using MarkerRepair.Takes.Io;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>Runs a verb body and maps failures to exit codes and one clear line on standard error.</summary>
internal static class VerbRunner
{
    public static int Run(CliConsole console, Func<int> body)
    {
        try
        {
            return body();
        }
        catch (TakeFormatException e)
        {
            console.Error.WriteLine("error: " + e.Message);
            return ExitCodes.BadInput;
        }
        catch (UsageException e)
        {
            console.Error.WriteLine("error: " + e.Message);
            return ExitCodes.BadInput;
        }
        catch (FileNotFoundException e)
        {
            console.Error.WriteLine($"error: {e.FileName ?? e.Message}: file not found");
            return ExitCodes.BadInput;
        }
        catch (DirectoryNotFoundException e)
        {
            console.Error.WriteLine("error: " + e.Message);
            return ExitCodes.BadInput;
        }
        catch (UnauthorizedAccessException e)
        {
            console.Error.WriteLine("error: " + e.Message);
            return ExitCodes.Failure;
        }
        catch (IOException e)
        {
            console.Error.WriteLine("error: " + e.Message);
            return ExitCodes.Failure;
        }
        catch (OperationCanceledException)
        {
            console.Error.WriteLine("cancelled");
            return ExitCodes.Failure;
        }
        catch (Exception e)
        {
            console.Error.WriteLine("internal error: " + e);
            return ExitCodes.Failure;
        }
    }
}
