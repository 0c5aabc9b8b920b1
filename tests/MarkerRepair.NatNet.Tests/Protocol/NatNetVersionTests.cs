using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

public sealed class NatNetVersionTests
{
    [Theory]
    [InlineData("4.1", 4, 1, 0, 0)]
    [InlineData("3.0.0.0", 3, 0, 0, 0)]
    [InlineData(" 2.9.1 ", 2, 9, 1, 0)]
    [InlineData("4.2.3.4", 4, 2, 3, 4)]
    public void TryParse_ValidText_GivesParts(string text, byte major, byte minor, byte build, byte revision)
    {
        Assert.True(NatNetVersion.TryParse(text, out var v));
        Assert.Equal((major, minor, build, revision), (v.Major, v.Minor, v.Build, v.Revision));
        Assert.Equal(v, NatNetVersion.Parse(v.ToString()));
    }

    [Theory]
    [InlineData(null)]
    [InlineData("")]
    [InlineData("4")]
    [InlineData("4.x")]
    [InlineData("4.1.0.0.0")]
    [InlineData("256.0")]
    [InlineData("-1.0")]
    public void TryParse_InvalidText_Fails(string? text)
    {
        Assert.False(NatNetVersion.TryParse(text, out _));
    }

    [Fact]
    public void Parse_InvalidText_NamesIt()
    {
        var e = Assert.Throws<FormatException>(() => NatNetVersion.Parse("four"));
        Assert.Contains("'four'", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void IsAtLeast_ComparesMajorMinorOnly()
    {
        var v = new NatNetVersion(2, 9, 9, 9);
        Assert.True(v.IsAtLeast(2, 9));
        Assert.True(v.IsAtLeast(2, 6));
        Assert.False(v.IsAtLeast(2, 11));
        Assert.False(v.IsAtLeast(3, 0));
        Assert.True(NatNetVersion.V4_1.IsAtLeast(3, 9));
        Assert.True(NatNetVersion.V3_0 < NatNetVersion.V3_1);
        Assert.True(new NatNetVersion(3, 0, 0, 1) > NatNetVersion.V3_0);
        Assert.Equal(NatNetVersion.V3_0, new NatNetVersion(3, 0, 0, 1).MajorMinor);
    }

    [Fact]
    public void IsSupported_CoversTwoToFour()
    {
        Assert.False(default(NatNetVersion).IsSupported);
        Assert.True(default(NatNetVersion).IsUnknown);
        Assert.False(new NatNetVersion(1, 9).IsSupported);
        Assert.True(NatNetVersion.Oldest.IsSupported);
        Assert.True(new NatNetVersion(4, 9).IsSupported);
        Assert.False(new NatNetVersion(5, 0).IsSupported);
    }

    [Fact]
    public void Bytes_RoundTrip()
    {
        Span<byte> b = stackalloc byte[4];
        new NatNetVersion(4, 2, 7, 9).CopyTo(b);
        Assert.Equal([4, 2, 7, 9], b.ToArray());
        Assert.Equal(new NatNetVersion(4, 2, 7, 9), NatNetVersion.FromBytes(b));
    }
}
