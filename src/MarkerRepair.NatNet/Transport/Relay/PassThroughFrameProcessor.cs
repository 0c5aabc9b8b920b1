using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Transport.Relay;

/// <summary>The default <see cref="IFrameProcessor"/>: leaves every frame unchanged (a bare relay).</summary>
public sealed class PassThroughFrameProcessor : IFrameProcessor
{
    /// <summary>The shared instance (stateless, thread-safe).</summary>
    public static PassThroughFrameProcessor Instance { get; } = new();

    /// <inheritdoc />
    public void Process(FrameOfData frame, ModelDefinitionsMessage? definitions)
    {
    }
}
