using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.MotiveCsv;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

public sealed class MotiveCsvRoundTripTests
{
    private static Take RoundTrip(Take take, MotiveCsvWriteOptions? options = null)
    {
        using var ms = new MemoryStream();
        MotiveCsvFile.Write(take, ms, options);
        ms.Position = 0;
        return MotiveCsvFile.Read(ms, "roundtrip.csv");
    }

    /// <summary>Half a unit of the sixth decimal, in metres, plus rounding slack.</summary>
    private static double Tolerance(LengthUnit unit) => 0.5e-6 * LengthUnits.MetresPer(unit) * 1.0001;

    [Theory]
    [InlineData(1)]
    [InlineData(MotiveCsvWriter.RowsPerChunk)]
    [InlineData(MotiveCsvWriter.RowsPerChunk + 1)]
    [InlineData(5 * MotiveCsvWriter.RowsPerChunk + 17)]
    public void Write_RowsFormattedInParallel_AreTheBytesOfARowByRowWrite(int frames)
    {
        var take = TestTakes.Random(frames, 5, frames, gapFraction: 0.2, bodies: true);
        using var parallel = new MemoryStream();
        using var serial = new MemoryStream();
        MotiveCsvWriter.Write(take, parallel, null, parallel: true);
        MotiveCsvWriter.Write(take, serial, null, parallel: false);
        Assert.True(parallel.ToArray().AsSpan().SequenceEqual(serial.ToArray()), "parallel and serial writes differ");
        parallel.Position = 0;
        var back = MotiveCsvFile.Read(parallel, "parallel.csv");
        Assert.Equal(frames, back.FrameCount);
        TestTakes.AssertSameMarkers(take, back, Tolerance(LengthUnit.Millimetres));
    }

    [Fact]
    public void Write_AStreamThatFailsMidway_ThrowsItsOwnError()
    {
        // The rows are written on another thread than the one formatting the next ones: its error comes out as it was.
        var take = TestTakes.Random(6 * MotiveCsvWriter.RowsPerChunk, 5, 3, gapFraction: 0.1, bodies: true);
        using var whole = new MemoryStream();
        MotiveCsvWriter.Write(take, whole, null, parallel: true);
        using var failing = new FailingStream(failAfterBytes: 3 << 20);
        var error = Assert.Throws<IOException>(() => MotiveCsvWriter.Write(take, failing, null, parallel: true));
        Assert.Equal(FailingStream.Message, error.Message);
        // It failed midway, and no write of it is still running once it has thrown.
        Assert.InRange(failing.Length, 3 << 20, whole.Length - 1);
        Assert.Equal(0, failing.WritesInFlight);
    }

    /// <summary>A stream that takes writes until it holds <c>failAfterBytes</c>, then throws (a full disk).</summary>
    private sealed class FailingStream(long failAfterBytes) : MemoryStream
    {
        public const string Message = "No space left on device";

        private int _inFlight;

        /// <summary>Writes running now.</summary>
        public int WritesInFlight => Volatile.Read(ref _inFlight);

        public override void Write(byte[] buffer, int offset, int count)
        {
            Interlocked.Increment(ref _inFlight);
            try
            {
                // Long enough that a write left running would still be inside when the caller has its error.
                Thread.Sleep(1);
                if (Length >= failAfterBytes)
                {
                    throw new IOException(Message);
                }
                base.Write(buffer, offset, count);
            }
            finally
            {
                Interlocked.Decrement(ref _inFlight);
            }
        }

        // (MemoryStream's span overload, in a derived type, comes back to the array one.)
        public override void Write(ReadOnlySpan<byte> buffer) => Write(buffer.ToArray(), 0, buffer.Length);
    }

    [Theory]
    [InlineData(LengthUnit.Millimetres, 1)]
    [InlineData(LengthUnit.Metres, 2)]
    [InlineData(LengthUnit.Centimetres, 3)]
    public void WriteRead_Markers_EqualToSixDecimals_GapsKept(LengthUnit unit, int seed)
    {
        var take = TestTakes.Random(200, 9, seed, gapFraction: 0.15, unit: unit);

        var back = RoundTrip(take);

        Assert.Equal(unit, back.SourceUnit);
        Assert.Equal(take.FrameRateHz, back.FrameRateHz);
        Assert.Equal(take.MarkerIds, back.MarkerIds);
        TestTakes.AssertSameMarkers(take, back, Tolerance(unit));
    }

    [FsCheck.Xunit.Property(MaxTest = 40)]
    public void WriteRead_RandomTakes_RoundTripToSixDecimals(int seed)
    {
        var unit = (LengthUnit)(Math.Abs(seed % 3));
        var take = TestTakes.Random(1 + Math.Abs(seed % 40), 1 + Math.Abs(seed % 6), seed, gapFraction: 0.3, bodies: seed % 2 == 0, unit: unit);

        var text = TestTakes.Text(s => MotiveCsvFile.Write(take, s));
        var back = MotiveCsvFile.Read(TestTakes.Utf8(text), "prop.csv");

        TestTakes.AssertSameMarkers(take, back, Tolerance(unit));
        Assert.Equal(take.RigidBodies.Count, back.RigidBodies.Count);
        Assert.Equal(text, TestTakes.Text(s => MotiveCsvFile.Write(back, s)));
    }

    [Fact]
    public void WriteRead_WriteAgain_IsByteIdentical()
    {
        var take = TestTakes.Random(150, 7, 11, gapFraction: 0.2, bodies: true);

        var first = TestTakes.Text(s => MotiveCsvFile.Write(take, s));
        var back = MotiveCsvFile.Read(TestTakes.Utf8(first), "first.csv");
        var second = TestTakes.Text(s => MotiveCsvFile.Write(back, s));

        Assert.Equal(first, second);
    }

    [Fact]
    public void WriteRead_RigidBodiesAndBones_KeepKindParentMarkersAndValues()
    {
        var take = TestTakes.Random(120, 4, 5, gapFraction: 0.1, bodies: true);
        var tol = Tolerance(LengthUnit.Millimetres);

        var back = RoundTrip(take);

        Assert.Equal(2, back.RigidBodies.Count);
        for (var b = 0; b < 2; b++)
        {
            var e = take.RigidBodies[b];
            var a = back.RigidBodies[b];
            Assert.Equal(e.Name, a.Name);
            Assert.Equal(e.Id, a.Id);
            Assert.Equal(e.Kind, a.Kind);
            Assert.Equal(e.Parent, a.Parent);
            Assert.Equal(e.HasMeanError, a.HasMeanError);
            Assert.Equal(e.Markers.Select(m => m.Name), a.Markers.Select(m => m.Name));
            Assert.Equal(e.Markers.Select(m => m.HasQuality), a.Markers.Select(m => m.HasQuality));
            for (var f = 0; f < take.FrameCount; f++)
            {
                TestTakes.AssertClose(e.Positions[f], a.Positions[f], tol, f);
                Assert.Equal(e.Rotations[f].IsValid, a.Rotations[f].IsValid);
                if (e.Rotations[f].IsValid)
                {
                    Assert.Equal(e.Rotations[f].X, a.Rotations[f].X, 6);
                    Assert.Equal(e.Rotations[f].W, a.Rotations[f].W, 6);
                }
                Assert.Equal(float.IsNaN(e.MeanErrorMetres[f]), float.IsNaN(a.MeanErrorMetres[f]));
                if (!float.IsNaN(e.MeanErrorMetres[f]))
                {
                    Assert.Equal(e.MeanErrorMetres[f], a.MeanErrorMetres[f], 9);
                }
                for (var k = 0; k < e.Markers.Count; k++)
                {
                    TestTakes.AssertClose(e.Markers[k].Positions[f], a.Markers[k].Positions[f], tol, f);
                    if (e.Markers[k].HasQuality && !float.IsNaN(e.Markers[k].Quality[f]))
                    {
                        Assert.Equal(e.Markers[k].Quality[f], a.Markers[k].Quality[f], 6);
                    }
                }
            }
        }
        TestTakes.AssertSameMarkers(take, back, tol);
    }

    [Fact]
    public void Write_UnitsOption_ConvertsAndStatesTheUnit()
    {
        var take = TestTakes.Random(10, 2, 3, gapFraction: 0, unit: LengthUnit.Millimetres);
        take.Set(0, 0, new Core.Geometry.Vec3(1.25, -0.5, 0.000001));

        var text = TestTakes.Text(s => MotiveCsvFile.Write(take, s, new MotiveCsvWriteOptions { Units = LengthUnit.Metres }));
        var back = MotiveCsvFile.Read(TestTakes.Utf8(text), "m.csv");

        Assert.Contains(",Length Units,Meters,", text, StringComparison.Ordinal);
        Assert.Contains("\n7,0.000000,1.250000000,-0.500000000,0.000001000,", text, StringComparison.Ordinal);
        Assert.Equal(LengthUnit.Metres, back.SourceUnit);
        TestTakes.AssertSameMarkers(take, back, 0.5e-6 * 1.0001);
    }

    [Fact]
    public void Write_Layout_IsMotives()
    {
        var take = TestTakes.Random(3, 1, 4, gapFraction: 0, bodies: true);
        take.Metadata.Add(new("Take Name", "Session 1"));
        take.Metadata.Add(new("Capture Start Time", "2023-11-28 10.27.58.765 DU."));
        take.Set(1, 0, Core.Geometry.Vec3.Missing);

        var lines = TestTakes.Text(s => MotiveCsvFile.Write(take, s)).Split('\n');

        Assert.Equal("Format Version,1.23,Take Name,Session 1,Take Notes,,Capture Frame Rate,120.000000,Export Frame Rate,120.000000,"
            + "Capture Start Time,2023-11-28 10.27.58.765 DU.,Capture Start Frame,7,Total Frames in Take,3,Total Exported Frames,3,"
            + "Rotation Type,Quaternion,Length Units,Millimeters,Coordinate Space,Global", lines[0]);
        Assert.Equal(string.Empty, lines[1]);
        Assert.StartsWith(",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body Marker,", lines[2]);
        Assert.EndsWith(",Bone Marker,Bone Marker,Bone Marker,Marker,Marker,Marker", lines[2]);
        Assert.StartsWith(",Name,RB1,RB1,", lines[3]);
        Assert.StartsWith(",ID,\"1\",\"1\",", lines[4]);
        Assert.StartsWith(",Parent,,,,,,,,,RB1,RB1,RB1,RB1,", lines[5]); // attached markers name their body
        Assert.Contains(",Skel:Root,Skel:Root,", lines[5], StringComparison.Ordinal);
        Assert.StartsWith(",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error,Position,Position,Position,Marker Quality,", lines[6]);
        Assert.StartsWith("Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,,X,Y,Z,,", lines[7]);
        Assert.EndsWith(",X,Y,Z", lines[7]);
        Assert.StartsWith("8,0.008333,", lines[9]);
        Assert.EndsWith(",,,", lines[9]); // the missing marker: empty cells
        Assert.Equal(lines[2].Split(',').Length, lines[8].Split(',').Length);
        Assert.DoesNotContain("NaN", string.Join("\n", lines), StringComparison.OrdinalIgnoreCase);
    }

    [Fact]
    public void Write_NoBoneParent_WritesNoParentRow()
    {
        var take = TestTakes.Random(3, 2, 4, gapFraction: 0);

        var text = TestTakes.Text(s => MotiveCsvFile.Write(take, s));

        Assert.DoesNotContain(",Parent,", text, StringComparison.Ordinal);
        Assert.Contains("\n,ID,\"1A2A8F98\",\"1A2A8F98\",\"1A2A8F98\",", text, StringComparison.Ordinal);
    }

    [Fact]
    public void WriteRead_EmptyTake_RoundTrips()
    {
        var take = new Take(100, 1, ["A", "B"], 0);

        var back = RoundTrip(take);

        Assert.Equal(0, back.FrameCount);
        Assert.Equal(["A", "B"], back.MarkerNames);
    }
}
