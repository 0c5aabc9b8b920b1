namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// The force-plate section or the device section of a frame: entries, their channels and the channels'
/// samples (float32, units of the device), all in reusable arrays. Not thread-safe.
/// </summary>
public sealed class AnalogSection
{
    /// <summary>The force plates or devices.</summary>
    public NatNetArray<AnalogDeviceData> Entries { get; } = new();

    /// <summary>All channels, grouped by entry.</summary>
    public NatNetArray<AnalogChannel> Channels { get; } = new();

    /// <summary>All samples, grouped by channel.</summary>
    public NatNetArray<float> Samples { get; } = new();

    /// <summary>Empties the section (storage kept).</summary>
    public void Clear()
    {
        Entries.Clear();
        Channels.Clear();
        Samples.Clear();
    }

    /// <summary>Appends an entry with no channels yet; add them with <see cref="AddChannel"/>.</summary>
    public void AddEntry(int id) => Entries.Add(new AnalogDeviceData(id, Channels.Count, 0));

    /// <summary>Appends a channel with its samples to the last entry.</summary>
    public void AddChannel(ReadOnlySpan<float> samples)
    {
        if (Entries.Count == 0)
        {
            throw new InvalidOperationException("AddEntry must be called before AddChannel");
        }
        ref var entry = ref Entries[Entries.Count - 1];
        entry = entry with { ChannelCount = entry.ChannelCount + 1 };
        Channels.Add(new AnalogChannel(Samples.Count, samples.Length));
        Samples.AddRange(samples);
    }

    /// <summary>The channels of entry <paramref name="entryIndex"/>.</summary>
    public Span<AnalogChannel> GetChannels(int entryIndex)
    {
        var e = Entries[entryIndex];
        return Channels.AsSpan(e.FirstChannel, e.ChannelCount);
    }

    /// <summary>The samples of channel <paramref name="channelIndex"/> (an index into <see cref="Channels"/>).</summary>
    public Span<float> GetSamples(int channelIndex)
    {
        var c = Channels[channelIndex];
        return Samples.AsSpan(c.FirstSample, c.SampleCount);
    }

    /// <summary>Copies another section (no allocation once capacity suffices).</summary>
    public void CopyFrom(AnalogSection source)
    {
        ArgumentNullException.ThrowIfNull(source);
        Entries.CopyFrom(source.Entries);
        Channels.CopyFrom(source.Channels);
        Samples.CopyFrom(source.Samples);
    }
}
