namespace MarkerRepair.NatNet.Tests.Transport;

/// <summary>The UDP loopback tests run one at a time: their timing checks (lost within 2 s, resumed within 2 s)
/// must not compete with each other for the machine's two cores.</summary>
[CollectionDefinition(Name, DisableParallelization = true)]
public sealed class LoopbackTestGroup
{
    public const string Name = "NatNet loopback";
}
