using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.TakeModel;

public sealed class FrameSeriesTests
{
    private const int Block = FrameSeries<Vec3>.BlockFrames;

    [Fact]
    public void FramesNeverWritten_ReadAsMissing_AndTakeNoBlock()
    {
        var series = new FrameSeries<Vec3>(3 * Block + 17, Vec3.Missing);
        Assert.Equal(3 * Block + 17, series.Length);
        Assert.Equal(series.Length, series.Count);
        Assert.Equal(0, series.AllocatedBlocks);
        Assert.All(series, p => Assert.False(p.IsValid));
    }

    [Fact]
    public void WrittenFrames_ReadBack_AndOnlyTheirBlocksAreAllocated()
    {
        var series = new FrameSeries<Vec3>(4 * Block, Vec3.Missing);
        series[5] = new Vec3(1, 2, 3);
        series[3 * Block + 1] = new Vec3(4, 5, 6);
        Assert.Equal(new Vec3(1, 2, 3), series[5]);
        Assert.Equal(new Vec3(4, 5, 6), series[3 * Block + 1]);
        // Its neighbours in the same block are still missing.
        Assert.False(series[4].IsValid);
        Assert.False(series[3 * Block].IsValid);
        Assert.Equal(2, series.AllocatedBlocks);
        Assert.Equal(2, series.Count(p => p.IsValid));
    }

    [Theory]
    [InlineData(-1)]
    [InlineData(100)]
    [InlineData(Block)]
    public void FramesOutsideTheSeries_Throw(int frame)
    {
        var series = new FrameSeries<float>(100, float.NaN);
        Assert.Throws<ArgumentOutOfRangeException>(() => series[frame]);
        Assert.Throws<ArgumentOutOfRangeException>(() => series[frame] = 1f);
    }

    [Fact]
    public void CopyTo_CopiesTheFirstFrames_AndAllocatesOnlyWhatWasWritten()
    {
        var source = new FrameSeries<Quat>(2 * Block + 10, Quat.Missing);
        source[1] = Quat.Identity;
        source[2 * Block + 9] = new Quat(0, 1, 0, 0);
        var target = new FrameSeries<Quat>(2 * Block + 5, Quat.Missing);
        source.CopyTo(target, 2 * Block + 5);
        Assert.Equal(Quat.Identity, target[1]);
        // Block 1 was never written; block 2 was, past the frames copied (which stay missing).
        Assert.Equal(2, target.AllocatedBlocks);
        Assert.Equal(1, target.Count(q => q.IsValid));
        Assert.Throws<ArgumentOutOfRangeException>(() => source.CopyTo(target, 2 * Block + 6));
    }

    [Fact]
    public void CopyTo_ATargetWrittenBefore_ReadsAsTheSource()
    {
        var source = new FrameSeries<float>(2 * Block, float.NaN);
        source[3] = 1f;
        var target = new FrameSeries<float>(2 * Block, float.NaN);
        target[3] = 5f;
        target[Block + 7] = 9f;
        source.CopyTo(target, 2 * Block);
        Assert.Equal(1f, target[3]);
        Assert.True(float.IsNaN(target[Block + 7]));
    }

    [Fact]
    public void Prepare_AllocatesTheBlockOfAFrame_EveryValueMissing()
    {
        var series = new FrameSeries<Quat>(3 * Block, Quat.Missing);
        series.Prepare(Block + 5);
        series.Prepare(Block + 6);
        Assert.Equal(1, series.AllocatedBlocks);
        Assert.All(series, q => Assert.False(q.IsValid));
        series[Block] = Quat.Identity;
        Assert.Equal(1, series.AllocatedBlocks);
        Assert.Equal(Quat.Identity, series[Block]);
        Assert.Throws<ArgumentOutOfRangeException>(() => series.Prepare(3 * Block));
    }

    [Fact]
    public void Prepare_FromAnotherThreadWhileOneWrites_LosesNoWrite()
    {
        const int blocks = 48;
        for (var round = 0; round < 4; round++)
        {
            var series = new FrameSeries<float>(blocks * Block, float.NaN);
            using var start = new Barrier(2);
            // The preparing thread races the writer from the far end and from the near end in turn.
            var order = round % 2;
            var preparer = new Thread(() =>
            {
                start.SignalAndWait();
                for (var b = 0; b < blocks; b++)
                {
                    series.Prepare((order == 0 ? b : blocks - 1 - b) * Block + b);
                }
            });
            preparer.Start();
            start.SignalAndWait();
            for (var f = 0; f < series.Length; f++)
            {
                series[f] = f;
            }
            preparer.Join();
            Assert.Equal(blocks, series.AllocatedBlocks);
            for (var f = 0; f < series.Length; f++)
            {
                Assert.Equal(f, series[f]);
            }
        }
    }
}
