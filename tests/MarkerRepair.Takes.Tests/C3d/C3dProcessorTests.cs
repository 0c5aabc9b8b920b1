using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.C3d;

namespace MarkerRepair.Takes.Tests.C3d;

/// <summary>Synthetic Intel, DEC and MIPS files, float and integer storage, built by hand in memory.</summary>
public sealed class C3dProcessorTests
{
    public static TheoryData<byte, bool> ProcessorsAndStorage => new()
    {
        { 84, true }, { 84, false }, { 85, true }, { 85, false }, { 86, true }, { 86, false },
    };

    [Fact]
    public void VaxEncoding_KnownValues()
    {
        var one = new byte[4];
        SyntheticC3d.WriteVax(one, 1f);
        Assert.Equal(new byte[] { 0x80, 0x40, 0x00, 0x00 }, one);
        Assert.Equal(1f, C3dNumberFormat.DecToSingle([0x80, 0x40, 0x00, 0x00]));
        Assert.Equal(0.5f, C3dNumberFormat.DecToSingle([0x00, 0x40, 0x00, 0x00]));
        Assert.Equal(-2f, C3dNumberFormat.DecToSingle([0x00, 0xC1, 0x00, 0x00]));
        Assert.Equal(0f, C3dNumberFormat.DecToSingle([0x00, 0x00, 0x00, 0x00]));
        Assert.True(float.IsNaN(C3dNumberFormat.DecToSingle([0x00, 0x80, 0x00, 0x00])));
    }

    [Theory]
    [InlineData(1f)]
    [InlineData(-1f)]
    [InlineData(0.14490029f)]
    [InlineData(160f)]
    [InlineData(-12345.678f)]
    [InlineData(3.0e-38f)]
    [InlineData(1.0e38f)]
    public void DecToSingle_InvertsVaxEncoding(float value)
    {
        var bytes = new byte[4];
        SyntheticC3d.WriteVax(bytes, value);
        Assert.Equal(value, C3dNumberFormat.DecToSingle(bytes));
    }

    [Theory]
    [MemberData(nameof(ProcessorsAndStorage))]
    public void Read_SyntheticFile_DecodesPointsResidualsMasksAndGaps(byte processor, bool floatStorage)
    {
        var scale = floatStorage ? -0.1f : 0.2f;
        float nan = floatStorage ? float.NaN : 0;
        var file = new SyntheticC3d
        {
            Processor = processor,
            FloatStorage = floatStorage,
            Scale = scale,
            Rate = 120,
            FirstFrameField = 11,
            Units = "mm",
            Labels = ["Hip:LASI", "Hip:RASI"],
            Points =
            [
                [105, -202, 301, 0x0305, 0, 0, 0, -1],
                [110, 210, 310, 0, 15, 25, 35, 0x7F01],
                [nan, 5, 6, 0, 0, 0, 0, 0],
            ],
        }.Build();

        var take = C3dFile.Read(new MemoryStream(file), "synthetic");

        Assert.Equal(["Hip:LASI", "Hip:RASI"], take.MarkerNames);
        Assert.Equal(3, take.FrameCount);
        Assert.Equal(10, take.FirstFrame);
        Assert.Equal(120, take.FrameRateHz);
        Assert.Equal(LengthUnit.Millimetres, take.SourceUnit);
        var unit = floatStorage ? 0.001 : (double)0.2f * 0.001;
        var step = (double)Math.Abs(scale);
        var a = take.Get(0, 0);
        Assert.Equal(105 * unit, a.X, 9);
        Assert.Equal(-202 * unit, a.Y, 9);
        Assert.Equal(301 * unit, a.Z, 9);
        Assert.Equal(5 * step * 0.001, take.Residuals![0], 7);
        Assert.False(take.IsPresent(0, 1));
        Assert.True(float.IsNaN(take.Residuals[1]));
        Assert.Equal(15 * unit, take.Get(1, 1).X, 9);
        Assert.Equal(1 * step * 0.001, take.Residuals[3], 7);
        Assert.Equal(0f, take.Residuals[2]);
        if (floatStorage)
        {
            Assert.False(take.IsPresent(2, 0), "NaN coordinate is missing");
        }
        Assert.False(take.IsPresent(2, 1), "all-zero coordinates are missing");
        var doc = (C3dDocument)take.SourceDocument!;
        Assert.Equal((C3dProcessorType)processor, doc.Processor);
        Assert.Equal(3, doc.CameraMask(0, 0));
        Assert.Equal(0x7F, doc.CameraMask(1, 1));
    }

    [Theory]
    [InlineData((byte)85)]
    [InlineData((byte)86)]
    public void Read_SyntheticFloatFileWithAnalog_DecodesAnalogWords(byte processor)
    {
        var file = new SyntheticC3d
        {
            Processor = processor,
            Labels = ["M"],
            Points = [[1, 2, 3, 0], [4, 5, 6, 0]],
            AnalogChannels = 2,
            AnalogSamplesPerFrame = 2,
            Analog = [[0.5f, -1.25f, 1000f, 3f], [7f, 8f, -9.5f, 0f]],
        }.Build();

        var doc = (C3dDocument)C3dFile.Read(new MemoryStream(file), "synthetic").SourceDocument!;

        Assert.Equal(2, doc.AnalogChannelCount);
        Assert.Equal([0.5f, -1.25f, 1000f, 3f], doc.AnalogFrame(0).ToArray());
        Assert.Equal([7f, 8f, -9.5f, 0f], doc.AnalogFrame(1).ToArray());
    }

    [Theory]
    [MemberData(nameof(ProcessorsAndStorage))]
    public void Rewrite_SyntheticFile_AsIntelKeepsValues(byte processor, bool floatStorage)
    {
        var file = new SyntheticC3d
        {
            Processor = processor,
            FloatStorage = floatStorage,
            Scale = floatStorage ? -0.1f : 0.2f,
            Labels = ["A", "B", "C"],
            Points = [[1, 2, 3, 0, 4, 5, 6, 0x0102, 0, 0, 0, -1], [7, 8, 9, 0x0A, -1, -2, -3, 0, 10, 11, 12, 0]],
        }.Build();
        var take = C3dFile.Read(new MemoryStream(file), "synthetic");

        var back = C3dRoundTripTests.RoundTrip(take, new C3dWriteOptions { IntegerStorage = !floatStorage });

        Assert.Equal(take.Positions, back.Positions);
        Assert.Equal(take.Residuals, back.Residuals);
        Assert.Equal(C3dProcessorType.Intel, ((C3dDocument)back.SourceDocument!).Processor);
        Assert.Equal(1, ((C3dDocument)back.SourceDocument!).CameraMask(0, 1));
    }

    [Theory]
    [InlineData((byte)84)]
    [InlineData((byte)86)]
    public void Read_IntegerFileWithUnsignedAnalog_ReadsWordsAsUnsignedAndRewritesThem(byte processor)
    {
        var file = new SyntheticC3d
        {
            Processor = processor,
            FloatStorage = false,
            Scale = 0.5f,
            Labels = ["M"],
            Points = [[1, 2, 3, 0], [4, 5, 6, 0]],
            AnalogChannels = 2,
            AnalogFormat = "UNSIGNED",
            Analog = [[40000, 1], [65535, 32768]],
        }.Build();

        var take = C3dFile.Read(new MemoryStream(file), "synthetic");
        var doc = (C3dDocument)take.SourceDocument!;
        Assert.True(doc.AnalogUnsigned);
        Assert.Equal([40000f, 1f], doc.AnalogFrame(0).ToArray());
        Assert.Equal([65535f, 32768f], doc.AnalogFrame(1).ToArray());

        var back = (C3dDocument)C3dRoundTripTests.RoundTrip(take, new C3dWriteOptions { IntegerStorage = true }).SourceDocument!;
        Assert.Equal([65535f, 32768f], back.AnalogFrame(1).ToArray());
    }
}
