using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.MotiveCsv;
using MarkerRepair.Takes.Trc;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

/// <summary>Data rows are parsed and written without allocation: doubling the rows adds only the take's own storage.</summary>
public sealed class MotiveCsvAllocationTests
{
    private static byte[] Csv(int frames)
    {
        using var ms = new MemoryStream();
        MotiveCsvFile.Write(TestTakes.Random(frames, 20, 9, gapFraction: 0.1, bodies: true), ms);
        return ms.ToArray();
    }

    private static byte[] Trc(int frames)
    {
        using var ms = new MemoryStream();
        TrcFile.Write(TestTakes.Random(frames, 20, 9, gapFraction: 0.1), ms);
        return ms.ToArray();
    }

    // Warm up (JIT, statics, and the tier-1 code and on-stack replacement of the long row loops, which can
    // otherwise land in the measured call and allocate a few kilobytes there), then the least of three measured
    // calls: a stray allocation of the runtime's (a late rejit) only adds.
    private static long Allocated(Action action) => AllocationProbe.Least(action, warmUps: 4, runs: 3);

    /// <summary>Bytes of take storage per frame: 20 markers, 2 bodies with 3 attached markers each.</summary>
    private static long StoragePerFrame(bool bodies) => bodies
        ? 20 * 24 + 2 * (24 + 32 + 4 + 3 * (24 + 4))
        : 20 * 24;

    [Fact]
    public void Read_DoublingTheRows_AllocatesOnlyTheTakeStorage()
    {
        // Rigid-body tracks take their storage in blocks of frames: whole blocks here, so that it doubles with the rows.
        const int frames = 2 * FrameSeries<Vec3>.BlockFrames;
        var small = Csv(frames);
        var large = Csv(2 * frames);

        var a = Allocated(() => MotiveCsvFile.Read(new MemoryStream(small), "small.csv"));
        var b = Allocated(() => MotiveCsvFile.Read(new MemoryStream(large), "large.csv"));

        var perExtraFrame = (b - a) / (double)frames;
        Assert.InRange(perExtraFrame, StoragePerFrame(true) * 0.9, StoragePerFrame(true) + 16);
    }

    [Fact]
    public void ReadTrc_DoublingTheRows_AllocatesOnlyTheTakeStorage()
    {
        var small = Trc(2000);
        var large = Trc(4000);

        var a = Allocated(() => TrcFile.Read(new MemoryStream(small), "small.trc"));
        var b = Allocated(() => TrcFile.Read(new MemoryStream(large), "large.trc"));

        var perExtraFrame = (b - a) / 2000.0;
        Assert.InRange(perExtraFrame, StoragePerFrame(false) * 0.9, StoragePerFrame(false) + 16);
    }

    [Fact]
    public void Write_DoublingTheRows_AllocatesNothingMore()
    {
        var small = TestTakes.Random(2000, 20, 9, gapFraction: 0.1, bodies: true);
        var large = TestTakes.Random(4000, 20, 9, gapFraction: 0.1, bodies: true);

        var a = Allocated(() => MotiveCsvFile.Write(small, Stream.Null));
        var b = Allocated(() => MotiveCsvFile.Write(large, Stream.Null));
        var c = Allocated(() => TrcFile.Write(small, Stream.Null));
        var d = Allocated(() => TrcFile.Write(large, Stream.Null));

        Assert.InRange(b - a, -1024, 1024);
        Assert.InRange(d - c, -1024, 1024);
    }

    [Fact]
    public void Read_WrongFrameCountInHeader_StillReadsEveryRow()
    {
        var take = TestTakes.Random(3000, 3, 2, gapFraction: 0);
        var text = TestTakes.Text(s => MotiveCsvFile.Write(take, s)).Replace("Total Exported Frames,3000", "Total Exported Frames,10", StringComparison.Ordinal);
        var noCount = text.Replace("Total Exported Frames,10,", "", StringComparison.Ordinal);

        var more = MotiveCsvFile.Read(TestTakes.Utf8(text), "more.csv");
        var none = MotiveCsvFile.Read(TestTakes.Utf8(noCount), "none.csv");

        Assert.Equal(3000, more.FrameCount);
        Assert.Equal(3000, none.FrameCount);
        Assert.Equal(take.Get(2999, 2).X, more.Get(2999, 2).X, 9);
        Assert.Equal(more.Positions, none.Positions);
    }
}
