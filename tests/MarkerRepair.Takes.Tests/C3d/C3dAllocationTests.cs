using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;
using MarkerRepair.Tests;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>The per-frame loops of the data section allocate nothing per frame.</summary>
public sealed class C3dAllocationTests
{
    [Fact]
    public void DataReader_DecodingEveryFrame_AllocatesNothing()
    {
        var bytes = File.ReadAllBytes(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        var layout = new C3dDataLayout(26, 64, true, 0.0833333358f, false);
        var data = bytes.AsMemory(10 * 512, (int)(450 * layout.FrameSize));
        var positions = new Vec3[450 * 26];
        var residuals = new float[450 * 26];
        var masks = new byte[450 * 26];
        var analog = new float[450 * 64];
        C3dDataReader.Read(data.Span, layout, C3dNumberFormat.Intel, 450, 0.001, positions, residuals, masks, analog);

        var allocated = AllocationProbe.Least(() =>
            C3dDataReader.Read(data.Span, layout, C3dNumberFormat.Intel, 450, 0.001, positions, residuals, masks, analog));

        Assert.Equal(0, allocated);
        Assert.Equal(0.24858334350585938, positions[0].X, 12);
    }

    [Fact]
    public void DataWriter_EncodingEveryFrame_AllocatesOnlyOneFrameBuffer()
    {
        var take = C3dFile.Read(C3dRealFileTests.PathOf("Eb015pr.c3d"));
        take.EnsureProvenance()[5] = SampleProvenance.Predicted;
        var doc = (C3dDocument)take.SourceDocument!;
        var map = new C3dPointMap(take, doc);
        var layout = new C3dDataLayout(26, 64, true, 0.0833333358f, false);
        C3dDataWriter.Write(Stream.Null, take, doc, map, layout, 0.001);

        var allocated = AllocationProbe.Least(() => C3dDataWriter.Write(Stream.Null, take, doc, map, layout, 0.001));

        // One 672-byte frame buffer for 450 frames; any per-frame allocation would exceed this.
        Assert.InRange(allocated, 0, 2048);
    }
}
