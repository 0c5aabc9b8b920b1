using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

public sealed class NatNetArrayTests
{
    [Fact]
    public void Clear_KeepsCapacity_AndAddReusesIt()
    {
        var a = new NatNetArray<int>();
        for (var i = 0; i < 100; i++)
        {
            a.Add(i);
        }
        var capacity = a.Capacity;
        a.Clear();
        Assert.Equal(0, a.Count);
        Assert.Equal(capacity, a.Capacity);
        a.AddRange([1, 2, 3]);
        Assert.Equal([1, 2, 3], a.AsSpan().ToArray());
        Assert.Equal(capacity, a.Capacity);
    }

    [Fact]
    public void Indexer_BeyondCount_Throws()
    {
        var a = new NatNetArray<int>(8);
        a.Add(5);
        Assert.Equal(5, a[0]);
        a[0] = 6;
        Assert.Equal(6, a[0]);
        Assert.Throws<ArgumentOutOfRangeException>(() => a[1]);
        Assert.Throws<ArgumentOutOfRangeException>(() => a.AsSpan(0, 2).Length);
    }

    [Fact]
    public void Frame_CopyFrom_IsDeepAndEqual()
    {
        var source = SampleFrames.Rich(NatNetVersion.V4_2);
        var copy = new FrameOfData();
        copy.CopyFrom(source);
        FrameAssert.Equal(source, copy);
        copy.LabeledMarkers[0] = copy.LabeledMarkers[0] with { Params = LabeledMarkerParams.Occluded };
        Assert.NotEqual(source.LabeledMarkers[0], copy.LabeledMarkers[0]);
    }

    [Fact]
    public void LabeledMarker_Id_PacksModelAndMarker()
    {
        var id = LabeledMarker.MakeId(2, 50007);
        var m = new LabeledMarker(id, default, 0, LabeledMarkerParams.None, 0);
        Assert.Equal(2, m.ModelId);
        Assert.Equal(50007, m.MarkerId);
        Assert.Equal((2 << 16) | 50007, id);
        Assert.Equal(65535, new LabeledMarker(LabeledMarker.MakeId(65535, 1), default, 0, default, 0).ModelId);
    }
}
