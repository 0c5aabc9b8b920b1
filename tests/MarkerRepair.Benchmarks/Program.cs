using BenchmarkDotNet.Running;

namespace MarkerRepair.Benchmarks;

/// <summary>Runs the benchmarks: <c>dotnet run -c Release --project tests/MarkerRepair.Benchmarks -- --filter '*'</c>.</summary>
public static class Program
{
    public static void Main(string[] args) => BenchmarkSwitcher.FromAssembly(typeof(Program).Assembly).Run(args);
}
