namespace MarkerRepair.Cli.Infrastructure;

/// <summary>The exit codes of every verb.</summary>
internal static class ExitCodes
{
    /// <summary>Success.</summary>
    public const int Ok = 0;

    /// <summary>A runtime failure (I/O error, unexpected fault).</summary>
    public const int Failure = 1;

    /// <summary>Bad input or usage: unreadable file, wrong arguments, port taken, address not local.</summary>
    public const int BadInput = 2;
}
