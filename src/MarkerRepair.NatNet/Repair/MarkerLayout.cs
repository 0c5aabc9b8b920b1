using System.Globalization;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Repair;

/// <summary>
/// The fixed marker layout a <see cref="NatNetRepairProcessor"/> repairs: one slot per labeled marker id
/// (<c>model &lt;&lt; 16 | marker</c>) named in the model definitions, then a preallocated number of spare
/// slots for ids that arrive in frames without being described. Built when the definitions change
/// (allocates); per-frame lookups (<see cref="TryGetSlot"/>, <see cref="MarkerSetSlots"/>) allocate nothing,
/// and so does <see cref="TryAssignSpare"/> (its dictionary is sized for every slot up front).
/// <para>
/// Slots from the definitions, in this order:
/// <list type="number">
/// <item>every marker set except Motive's <c>all</c>: its model id is the id of the rigid body, skeleton
/// or asset of the same name, otherwise the lowest id not used by any of those (the rule
/// <see cref="Transport.Streaming.TakeFrameBuilder"/> follows); marker <c>k</c> (0-based) has id
/// <c>model &lt;&lt; 16 | (k + 1)</c> and the label <c>Set:Marker</c>;</item>
/// <item>rigid-body markers (3.0+ descriptions) not already covered: id <c>body &lt;&lt; 16 | (k + 1)</c>;</item>
/// <item>4.1+ asset markers not already covered: id <c>asset &lt;&lt; 16 | marker id</c>.</item>
/// </list>
/// The <c>all</c> set's entries are mapped to slots by their full label (<c>Set:Marker</c>) or by Motive's
/// <c>Set_k</c> naming, and left alone when neither matches.
/// </para>
/// Not thread-safe: owned by one processor.
/// </summary>
internal sealed class MarkerLayout
{
    /// <summary>The marker set Motive uses for every labeled marker.</summary>
    public const string AllMarkerSetName = "all";

    private readonly string[] _names;
    private readonly int[] _ids;
    private readonly Dictionary<int, int> _slotById;
    private readonly Dictionary<string, int[]> _setSlots;

    private MarkerLayout(List<(int Id, string Name)> defined, Dictionary<string, int[]> setSlots, int spareCapacity)
    {
        DefinedCount = defined.Count;
        SpareCapacity = spareCapacity;
        var total = DefinedCount + spareCapacity;
        _names = new string[total];
        _ids = new int[total];
        _slotById = new Dictionary<int, int>(total);
        for (var i = 0; i < defined.Count; i++)
        {
            _names[i] = defined[i].Name;
            _ids[i] = defined[i].Id;
            _slotById[defined[i].Id] = i;
        }
        for (var i = 0; i < spareCapacity; i++)
        {
            _names[DefinedCount + i] = string.Create(CultureInfo.InvariantCulture, $"(undescribed {i + 1})");
        }
        _setSlots = setSlots;
    }

    /// <summary>Slots named by the definitions (the first slots).</summary>
    public int DefinedCount { get; }

    /// <summary>Spare slots for undescribed ids.</summary>
    public int SpareCapacity { get; }

    /// <summary>Spare slots assigned so far.</summary>
    public int SpareUsed { get; private set; }

    /// <summary>All slots, defined and spare.</summary>
    public int SlotCount => _names.Length;

    /// <summary>Slot labels (spare slots carry a placeholder, fixed at construction).</summary>
    public IReadOnlyList<string> Names => _names;

    /// <summary>The labeled-marker id of a slot (0 for a spare slot not yet assigned).</summary>
    public int IdOf(int slot) => _ids[slot];

    /// <summary>The slot of a labeled-marker id, when it has one.</summary>
    public bool TryGetSlot(int id, out int slot) => _slotById.TryGetValue(id, out slot);

    /// <summary>Gives an undescribed id the next spare slot; false when all are taken.</summary>
    public bool TryAssignSpare(int id, out int slot)
    {
        if (SpareUsed >= SpareCapacity)
        {
            slot = -1;
            return false;
        }
        slot = DefinedCount + SpareUsed++;
        _ids[slot] = id;
        _slotById[id] = slot;
        return true;
    }

    /// <summary>Per entry of the named marker set, its slot or -1; null when the set is not in the definitions.</summary>
    public int[]? MarkerSetSlots(string setName) => _setSlots.TryGetValue(setName, out var slots) ? slots : null;

    /// <summary>True when <paramref name="other"/> describes the same slots and marker-set mapping (so a session can carry on).</summary>
    public bool SameDefinedLayout(MarkerLayout other)
    {
        ArgumentNullException.ThrowIfNull(other);
        if (other.DefinedCount != DefinedCount || other.SpareCapacity != SpareCapacity || other._setSlots.Count != _setSlots.Count)
        {
            return false;
        }
        for (var i = 0; i < DefinedCount; i++)
        {
            if (other._ids[i] != _ids[i] || !string.Equals(other._names[i], _names[i], StringComparison.Ordinal))
            {
                return false;
            }
        }
        foreach (var (name, slots) in _setSlots)
        {
            if (!other._setSlots.TryGetValue(name, out var theirs) || !slots.AsSpan().SequenceEqual(theirs))
            {
                return false;
            }
        }
        return true;
    }

    /// <summary>Builds the layout of <paramref name="definitions"/> (null: spare slots only).</summary>
    public static MarkerLayout Build(ModelDefinitionsMessage? definitions, int spareCapacity)
    {
        ArgumentOutOfRangeException.ThrowIfNegative(spareCapacity);
        var defined = new List<(int Id, string Name)>();
        var setSlots = new Dictionary<string, int[]>(StringComparer.Ordinal);
        if (definitions is null)
        {
            return new MarkerLayout(defined, setSlots, spareCapacity);
        }

        var modelIdByName = new Dictionary<string, int>(StringComparer.Ordinal);
        var used = new HashSet<int>();
        foreach (var d in definitions.Descriptions)
        {
            switch (d)
            {
                case RigidBodyDescription rb:
                    modelIdByName.TryAdd(rb.Name, rb.Id);
                    used.Add(rb.Id);
                    break;
                case SkeletonDescription sk:
                    modelIdByName.TryAdd(sk.Name, sk.Id);
                    used.Add(sk.Id);
                    break;
                case AssetDescription asset:
                    modelIdByName.TryAdd(asset.Name, asset.Id);
                    used.Add(asset.Id);
                    break;
            }
        }

        var slotById = new Dictionary<int, int>();
        var slotByLabel = new Dictionary<string, int>(StringComparer.Ordinal);
        int SlotFor(int id, string label)
        {
            if (!slotById.TryGetValue(id, out var slot))
            {
                slot = defined.Count;
                defined.Add((id, label));
                slotById[id] = slot;
            }
            slotByLabel.TryAdd(label, slot);
            return slot;
        }

        MarkerSetDescription? all = null;
        foreach (var d in definitions.Descriptions)
        {
            if (d is not MarkerSetDescription set)
            {
                continue;
            }
            if (string.Equals(set.Name, AllMarkerSetName, StringComparison.OrdinalIgnoreCase))
            {
                all ??= set;
                continue;
            }
            if (setSlots.ContainsKey(set.Name))
            {
                continue;
            }
            if (!modelIdByName.TryGetValue(set.Name, out var model))
            {
                model = NextFree(used);
                modelIdByName[set.Name] = model;
            }
            var slots = new int[set.MarkerNames.Count];
            for (var k = 0; k < slots.Length; k++)
            {
                if (k >= 0xFFFF)
                {
                    slots[k] = -1;
                    continue;
                }
                var slot = SlotFor(LabeledMarker.MakeId(model, k + 1), set.Name + ":" + set.MarkerNames[k]);
                slotByLabel.TryAdd(string.Create(CultureInfo.InvariantCulture, $"{set.Name}_{k + 1}"), slot);
                slots[k] = slot;
            }
            setSlots[set.Name] = slots;
        }

        foreach (var d in definitions.Descriptions)
        {
            switch (d)
            {
                case RigidBodyDescription rb:
                    for (var k = 0; k < rb.Markers.Count && k < 0xFFFF; k++)
                    {
                        var name = string.IsNullOrEmpty(rb.Markers[k].Name)
                            ? string.Create(CultureInfo.InvariantCulture, $"Marker{k + 1}")
                            : rb.Markers[k].Name;
                        SlotFor(LabeledMarker.MakeId(rb.Id, k + 1), rb.Name + ":" + name);
                    }
                    break;
                case AssetDescription asset:
                    foreach (var m in asset.Markers)
                    {
                        SlotFor(LabeledMarker.MakeId(asset.Id, m.Id), asset.Name + ":" + m.Name);
                    }
                    break;
            }
        }

        if (all is not null)
        {
            var slots = new int[all.MarkerNames.Count];
            for (var k = 0; k < slots.Length; k++)
            {
                slots[k] = slotByLabel.TryGetValue(all.MarkerNames[k], out var slot) ? slot : -1;
            }
            setSlots[all.Name] = slots;
        }
        return new MarkerLayout(defined, setSlots, spareCapacity);
    }

    private static int NextFree(HashSet<int> used)
    {
        var id = 1;
        while (!used.Add(id))
        {
            id++;
        }
        return id;
    }
}
