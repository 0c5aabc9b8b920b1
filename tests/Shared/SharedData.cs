// Linked into every test project. Locates the read-only real data in ../shared/data.
namespace MarkerRepair.Tests;

/// <summary>
/// Finds <c>../shared/data</c> beside the repository (or <c>MARKERREPAIR_SHARED_DATA</c>).
/// A test that needs the data and cannot find it fails: it is never silently skipped.
/// </summary>
internal static class SharedData
{
    private static readonly Lazy<string?> Root = new(FindRoot);

    /// <summary>The absolute path of a file below shared/data, e.g. <c>takes/kineticstoolkit/Eb015pr.c3d</c>.</summary>
    public static string File(string relative)
    {
        var root = Root.Value ?? throw new InvalidOperationException(
            "shared data not found: set MARKERREPAIR_SHARED_DATA or put the 'shared' folder beside the repository (../shared/data).");
        var path = Path.Combine(root, relative);
        if (!System.IO.File.Exists(path))
        {
            throw new FileNotFoundException($"shared data file missing: {path}", path);
        }
        return path;
    }

    /// <summary>The absolute path of a folder below shared/data.</summary>
    public static string Directory(string relative)
    {
        var root = Root.Value ?? throw new InvalidOperationException(
            "shared data not found: set MARKERREPAIR_SHARED_DATA or put the 'shared' folder beside the repository (../shared/data).");
        return Path.Combine(root, relative);
    }

    private static string? FindRoot()
    {
        var env = Environment.GetEnvironmentVariable("MARKERREPAIR_SHARED_DATA");
        if (!string.IsNullOrEmpty(env) && System.IO.Directory.Exists(env))
        {
            return env;
        }
        var dir = new DirectoryInfo(AppContext.BaseDirectory);
        while (dir is not null)
        {
            var candidate = Path.Combine(dir.FullName, "shared", "data");
            if (System.IO.Directory.Exists(candidate) && System.IO.File.Exists(Path.Combine(candidate, "README.md")))
            {
                return candidate;
            }
            dir = dir.Parent;
        }
        return null;
    }

    /// <summary>The repository root (the folder holding MarkerRepair.sln).</summary>
    public static string RepoRoot()
    {
        var dir = new DirectoryInfo(AppContext.BaseDirectory);
        while (dir is not null)
        {
            if (System.IO.File.Exists(Path.Combine(dir.FullName, "MarkerRepair.sln")))
            {
                return dir.FullName;
            }
            dir = dir.Parent;
        }
        throw new InvalidOperationException("MarkerRepair.sln not found above " + AppContext.BaseDirectory);
    }
}
