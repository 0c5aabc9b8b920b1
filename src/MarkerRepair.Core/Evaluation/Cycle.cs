using MarkerRepair.Core.Synthesis;

namespace MarkerRepair.Core.Evaluation;

/// <summary>Deals 0..n-1 in a random order, reshuffling after each full pass, so every item comes
/// up once before any comes up twice.</summary>
internal sealed class Cycle
{
    private readonly Xoshiro256 _rng;
    private readonly int[] _order;
    private int _next;

    public Cycle(Xoshiro256 rng, int count)
    {
        ArgumentOutOfRangeException.ThrowIfNegativeOrZero(count);
        _rng = rng;
        _order = new int[count];
        for (var i = 0; i < count; i++)
        {
            _order[i] = i;
        }
        _next = count;
    }

    public int Next()
    {
        if (_next == _order.Length)
        {
            _rng.Shuffle(_order);
            _next = 0;
        }
        return _order[_next++];
    }
}
