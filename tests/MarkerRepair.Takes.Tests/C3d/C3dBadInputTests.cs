using System.Buffers.Binary;
using System.Text;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;
using MarkerRepair.Takes.Io;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Hostile and broken files: always a <see cref="TakeFormatException"/> naming the file and a
/// location, never another exception type.</summary>
public sealed class C3dBadInputTests
{
    private const string Name = "bad.c3d";

    private static readonly Lazy<byte[]> Tennis = new(() => File.ReadAllBytes(C3dRealFileTests.PathOf("kinematics_tennis_serve.c3d")));

    private static TakeFormatException Fails(byte[] bytes)
    {
        var e = Assert.Throws<TakeFormatException>(() => C3dFile.Read(new MemoryStream(bytes), Name));
        Assert.Equal(Name, e.FilePath);
        Assert.False(string.IsNullOrEmpty(e.Location), "the error names a location");
        Assert.Contains(e.Location, e.Message, StringComparison.Ordinal);
        return e;
    }

    /// <summary>A small valid file (3 markers, 20 frames) written by the production writer.</summary>
    internal static byte[] SmallFile()
    {
        var take = new Take(100, 0, ["A", "B", "C"], 20);
        for (var f = 0; f < 20; f++)
        {
            for (var m = 0; m < 3; m++)
            {
                if ((f + m) % 7 != 0)
                {
                    take.Set(f, m, new Vec3(0.1 * m + 0.01 * f, 1 + 0.001 * f, 0.5));
                }
            }
        }
        using var stream = new MemoryStream();
        C3dFile.Write(take, stream);
        return stream.ToArray();
    }

    /// <summary>Offset of the name of parameter <paramref name="name"/> in the first parameter block(s).</summary>
    private static int FindRecord(byte[] bytes, string name)
    {
        var needle = Encoding.ASCII.GetBytes(name);
        for (var i = 514; i + needle.Length < Math.Min(bytes.Length, 8192); i++)
        {
            if (bytes[i - 2] == needle.Length && (sbyte)bytes[i - 1] > 0 && bytes.AsSpan(i, needle.Length).SequenceEqual(needle))
            {
                return i;
            }
        }
        throw new InvalidOperationException("record not found: " + name);
    }

    [Theory]
    [InlineData(0)]
    [InlineData(1)]
    [InlineData(2)]
    [InlineData(100)]
    [InlineData(511)]
    [InlineData(512)]
    [InlineData(513)]
    [InlineData(515)]
    [InlineData(700)]
    [InlineData(1500)]
    [InlineData(3584)]
    [InlineData(3600)]
    [InlineData(100_000)]
    [InlineData(684_991)]
    public void Read_TruncatedTennisServe_Throws(int length)
    {
        var e = Fails(Tennis.Value.AsSpan(0, length).ToArray());
        Assert.StartsWith("byte ", e.Location, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_WrongMagic_NamesByte1()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        bytes[1] = 0x51;
        var e = Fails(bytes);
        Assert.Equal("byte 1", e.Location);
        Assert.Contains("0x50", e.Reason, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_ParameterBlockCountTooSmall_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        bytes[512 + 2] = 1;
        Fails(bytes);
    }

    [Fact]
    public void Read_ParameterBlockCountPastEndOfFile_Throws()
    {
        var bytes = SmallFile();
        bytes[512 + 2] = 255;
        var e = Fails(bytes);
        Assert.Equal("byte 514", e.Location);
    }

    [Fact]
    public void Read_ParameterBlockCountZero_Throws()
    {
        var bytes = SmallFile();
        bytes[512 + 2] = 0;
        Fails(bytes);
    }

    [Fact]
    public void Read_RecordOffsetPastSection_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        var at = FindRecord(bytes, "RATE");
        BinaryPrimitives.WriteInt16LittleEndian(bytes.AsSpan(at + 4), 0x7FFF);
        var e = Fails(bytes);
        Assert.Equal($"byte {at + 4}", e.Location);
    }

    [Fact]
    public void Read_DimensionsLargerThanRecord_NamesParameter()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        var at = FindRecord(bytes, "LABELS");
        // name, offset (2), type, dimension count, dimensions...
        Assert.Equal(2, bytes[at + 6 + 3]);
        bytes[at + 6 + 4] = 255;
        bytes[at + 6 + 5] = 255;
        var e = Fails(bytes);
        Assert.Equal("parameter POINT:LABELS", e.Location);
    }

    [Fact]
    public void Read_UnknownParameterType_NamesParameter()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        var at = FindRecord(bytes, "SCALE");
        bytes[at + 5 + 2] = 3;
        var e = Fails(bytes);
        Assert.Equal("parameter POINT:SCALE", e.Location);
    }

    [Fact]
    public void Read_ZeroScale_NamesPointScale()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        var at = FindRecord(bytes, "SCALE");
        BinaryPrimitives.WriteSingleLittleEndian(bytes.AsSpan(at + 5 + 4), 0f);
        var e = Fails(bytes);
        Assert.Equal("parameter POINT:SCALE", e.Location);
    }

    [Fact]
    public void Read_PointFramesLargerThanData_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        var at = FindRecord(bytes, "FRAMES");
        Assert.Equal(1092, BinaryPrimitives.ReadInt16LittleEndian(bytes.AsSpan(at + 6 + 4)));
        BinaryPrimitives.WriteInt16LittleEndian(bytes.AsSpan(at + 6 + 4), 5000);
        var e = Fails(bytes);
        Assert.Contains("5000", e.Reason, StringComparison.Ordinal);
        Assert.Equal($"byte {bytes.Length}", e.Location);
    }

    [Fact]
    public void Read_HeaderLastFrameLargerThanData_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        BinaryPrimitives.WriteUInt16LittleEndian(bytes.AsSpan(8), 60000);
        Fails(bytes);
    }

    [Fact]
    public void Read_DataStartPastEnd_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        BinaryPrimitives.WriteUInt16LittleEndian(bytes.AsSpan(16), 60000);
        Fails(bytes);
    }

    [Fact]
    public void Read_UnknownProcessorType_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        bytes[512 + 3] = 0x42;
        Assert.Equal("byte 515", Fails(bytes).Location);
    }

    [Fact]
    public void Read_ParameterBlockZero_Throws()
    {
        var bytes = (byte[])Tennis.Value.Clone();
        bytes[0] = 0;
        Assert.Equal("byte 0", Fails(bytes).Location);
    }

    [Fact]
    public void Read_ParameterBlockPastEnd_Throws()
    {
        var bytes = SmallFile();
        bytes[0] = 200;
        Fails(bytes);
    }

    [Fact]
    public void Read_EmptyStream_Throws() => Fails([]);

    [Fact]
    public void Read_Path_ErrorNamesThePath()
    {
        var path = Path.Combine(Path.GetTempPath(), "markerrepair-c3d-" + Guid.NewGuid().ToString("N") + ".c3d");
        File.WriteAllBytes(path, Tennis.Value.AsSpan(0, 2000).ToArray());
        try
        {
            var e = Assert.Throws<TakeFormatException>(() => C3dFile.Read(path));
            Assert.Equal(path, e.FilePath);
            Assert.StartsWith(path, e.Message, StringComparison.Ordinal);
        }
        finally
        {
            File.Delete(path);
        }
    }

    [Fact]
    public void Read_RandomCorruption_OnlyEverThrowsTakeFormatException()
    {
        var original = SmallFile();
        var random = new Random(12345);
        var failures = 0;
        for (var iteration = 0; iteration < 4000; iteration++)
        {
            var bytes = (byte[])original.Clone();
            var edits = 1 + random.Next(4);
            for (var k = 0; k < edits; k++)
            {
                // Mostly the header and parameters, where sizes live.
                var at = random.Next(4) == 0 ? random.Next(bytes.Length) : random.Next(Math.Min(bytes.Length, 1536));
                bytes[at] = (byte)random.Next(256);
            }
            if (random.Next(5) == 0)
            {
                bytes = bytes.AsSpan(0, random.Next(bytes.Length)).ToArray();
            }
            try
            {
                C3dFile.Read(new MemoryStream(bytes), Name);
            }
            catch (TakeFormatException e)
            {
                Assert.False(string.IsNullOrEmpty(e.Location));
                failures++;
            }
        }
        // Sanity: the corruption does hit sizes often enough to be a real test.
        Assert.InRange(failures, 100, 4000);
    }
}
