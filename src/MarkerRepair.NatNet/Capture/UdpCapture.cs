namespace MarkerRepair.NatNet.Capture;

/// <summary>Reads every UDP datagram of a pcapng capture (convenience over <see cref="PcapngReader"/> and <see cref="UdpDatagramExtractor"/>).</summary>
public static class UdpCapture
{
    /// <summary>
    /// All UDP datagrams in <paramref name="file"/>, in capture order. Throws <see cref="InvalidDataException"/>
    /// naming the byte offset when a block is malformed.
    /// </summary>
    public static IReadOnlyList<CapturedUdpDatagram> ReadUdpDatagrams(ReadOnlyMemory<byte> file)
    {
        var reader = new PcapngReader(file);
        var extractor = new UdpDatagramExtractor();
        var result = new List<CapturedUdpDatagram>();
        while (reader.TryReadNext(out var packet))
        {
            if (extractor.TryExtract(packet, out var datagram))
            {
                result.Add(datagram!);
            }
        }
        if (reader.Error is not null)
        {
            throw new InvalidDataException(reader.Error);
        }
        return result;
    }

    /// <summary>All UDP datagrams of the pcapng file at <paramref name="path"/>; errors name the file and byte offset.</summary>
    public static IReadOnlyList<CapturedUdpDatagram> ReadUdpDatagrams(string path)
    {
        var bytes = File.ReadAllBytes(path);
        try
        {
            return ReadUdpDatagrams(bytes);
        }
        catch (InvalidDataException e)
        {
            throw new InvalidDataException($"{path}: {e.Message}", e);
        }
    }
}
