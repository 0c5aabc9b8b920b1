using System.Globalization;
using System.Text;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes.Io;
using MarkerRepair.Takes.MotiveCsv;

namespace MarkerRepair.Takes.Tests.MotiveCsv;

/// <summary>
/// A hand-built skeleton-style export with every quirk at once: BOM, CRLF, quoted cells, trailing
/// commas on every line (a spreadsheet's re-save), a Parent row, Rigid Body, Rigid Body Marker, Bone,
/// Bone Marker and Marker columns, empty cells, Centimeters or Meters.
/// </summary>
public sealed class MotiveCsvSyntheticTests
{
    private sealed record Col(string Type, string Name, string Id, string Parent, string Component, string Axis);

    private static readonly Col[] Columns = BuildColumns();

    private const int Frames = 3;

    private static Col[] BuildColumns()
    {
        var cols = new List<Col>();
        void Body(string type, string name, string id, string parent, bool meanError)
        {
            foreach (var a in new[] { "X", "Y", "Z", "W" })
            {
                cols.Add(new(type, name, id, parent, "Rotation", a));
            }
            foreach (var a in new[] { "X", "Y", "Z" })
            {
                cols.Add(new(type, name, id, parent, "Position", a));
            }
            if (meanError)
            {
                cols.Add(new(type, name, id, parent, "Mean Marker Error", ""));
            }
        }
        void Point(string type, string name, string id, string parent, bool quality)
        {
            foreach (var a in new[] { "X", "Y", "Z" })
            {
                cols.Add(new(type, name, id, parent, "Position", a));
            }
            if (quality)
            {
                cols.Add(new(type, name, id, parent, "Marker Quality", ""));
            }
        }
        Body("Rigid Body", "RB1", "1", "", meanError: true);
        Point("Rigid Body Marker", "RB1:Marker1", "1", "", quality: true);
        Body("Rigid Body", "RB2", "4", "", meanError: false);
        Point("Rigid Body Marker", "RB2:Marker1", "4", "", quality: false);
        Point("Rigid Body Marker", "RB1:Marker2", "1", "", quality: true); // after RB2: found by its name prefix
        Body("Bone", "Skel:Hip", "2", "", meanError: true);
        Point("Bone Marker", "Skel:WaistLFront", "2", "", quality: true); // found by order (after Hip)
        Body("Bone", "Skel:Ab", "3", "Skel:Hip", meanError: true);
        Point("Bone Marker", "Skel:Chest", "3", "Skel:Ab", quality: false); // found by the Parent row
        Point("Marker", "Skel:WaistLFront", "\"A, 1\"", "", quality: false);
        Point("Marker", "Unlabeled 1036", "1036", "", quality: false);
        return [.. cols];
    }

    /// <summary>The text of data cell (frame, column), column counted from 0 = Frame; empty where missing.</summary>
    private static string Cell(int frame, int column)
    {
        var col = Columns[column - 2];
        if ((col.Name == "Unlabeled 1036" && frame == 1) || (col.Name == "RB2" && col.Component == "Rotation" && frame == 2)
            || (col.Name == "Skel:Chest" && frame == 0))
        {
            return string.Empty;
        }
        var value = col.Component switch
        {
            "Rotation" => 0.1 * (column % 7) - 0.3 + frame * 0.01,
            "Marker Quality" => 0.5 + frame * 0.1,
            "Mean Marker Error" => 0.012345 + frame * 0.001,
            _ => (column - 1) * 1.5 + frame * 0.25 - 20.123456,
        };
        return value.ToString("F6", CultureInfo.InvariantCulture);
    }

    private static double Value(int frame, int column) => double.Parse(Cell(frame, column), CultureInfo.InvariantCulture);

    private static int Column(string name, string component, string axis)
    {
        for (var i = 0; i < Columns.Length; i++)
        {
            var c = Columns[i];
            if (c.Name == name && c.Component == component && c.Axis == axis && !(c.Type == "Marker" && name == "Skel:WaistLFront"))
            {
                return i + 2;
            }
        }
        throw new InvalidOperationException(name);
    }

    private static string BuildCsv(string units, string rotationType = "Quaternion")
    {
        var sb = new StringBuilder();
        const string pad = ",,,,,,";
        void Line(string text) => sb.Append(text).Append(pad).Append("\r\n");
        Line($"Format Version,1.23,Take Name,\"walk, trial \"\"2\"\"\",Take Notes,,Capture Frame Rate,120.000000,Export Frame Rate,100.000000,"
            + $"Capture Start Time,2024-03-01 02.15.07.123 PM,Capture Start Frame,500,Total Frames in Take,{Frames},Total Exported Frames,{Frames},"
            + $"Rotation Type,{rotationType},Length Units,{units},Coordinate Space,Global");
        Line(string.Empty);
        Line(",Type," + string.Join(",", Columns.Select(c => c.Type)));
        Line(",Name," + string.Join(",", Columns.Select(c => c.Name)));
        Line(",ID," + string.Join(",", Columns.Select(c => c.Id)));
        Line(",Parent," + string.Join(",", Columns.Select(c => c.Parent)));
        Line(",," + string.Join(",", Columns.Select(c => c.Component)));
        Line("Frame,Time (Seconds)," + string.Join(",", Columns.Select(c => c.Axis)));
        for (var f = 0; f < Frames; f++)
        {
            var cells = new List<string> { (10 + f).ToString(CultureInfo.InvariantCulture), (f / 100.0).ToString("F6", CultureInfo.InvariantCulture) };
            for (var c = 2; c < Columns.Length + 2; c++)
            {
                cells.Add(Cell(f, c));
            }
            Line(string.Join(",", cells));
        }
        return sb.ToString();
    }

    private static Take ReadSynthetic(string units, string rotationType = "Quaternion") =>
        MotiveCsvFile.Read(TestTakes.Utf8(BuildCsv(units, rotationType), bom: true), "synthetic.csv");

    [Theory]
    [InlineData("Centimeters", LengthUnit.Centimetres, 100.0)]
    [InlineData("Meters", LengthUnit.Metres, 1.0)]
    [InlineData("Millimeters", LengthUnit.Millimetres, 1000.0)]
    public void Read_Synthetic_MarkersInMetres(string units, LengthUnit unit, double perMetre)
    {
        var take = ReadSynthetic(units);

        Assert.Equal(unit, take.SourceUnit);
        Assert.Equal(100.0, take.FrameRateHz); // Export Frame Rate, not Capture Frame Rate
        Assert.Equal(10, take.FirstFrame);
        Assert.Equal(Frames, take.FrameCount);
        Assert.Equal(["Skel:WaistLFront", "Unlabeled 1036"], take.MarkerNames);
        Assert.Equal(["A, 1", "1036"], take.MarkerIds);
        var x = Column("Unlabeled 1036", "Position", "X");
        Assert.Equal(Value(0, x) / perMetre, take.Get(0, 1).X, 12);
        Assert.Equal(Value(2, x + 2) / perMetre, take.Get(2, 1).Z, 12);
        Assert.False(take.IsPresent(1, 1));
        Assert.True(take.IsPresent(1, 0));
        Assert.Equal("walk, trial \"2\"", take.Metadata[1].Value);
        Assert.Equal("2024-03-01 02.15.07.123 PM", take.Metadata.Single(p => p.Key == "Capture Start Time").Value);
    }

    [Theory]
    [InlineData("Centimeters", 100.0)]
    [InlineData("Meters", 1.0)]
    public void Read_Synthetic_RigidBodiesBonesAndTheirMarkers(string units, double perMetre)
    {
        var take = ReadSynthetic(units);

        Assert.Equal(["RB1", "RB2", "Skel:Hip", "Skel:Ab"], take.RigidBodies.Select(b => b.Name).ToArray());
        var rb1 = take.RigidBodies[0];
        var rb2 = take.RigidBodies[1];
        var hip = take.RigidBodies[2];
        var ab = take.RigidBodies[3];
        Assert.Equal(RigidBodyKind.RigidBody, rb1.Kind);
        Assert.Equal(RigidBodyKind.Bone, hip.Kind);
        Assert.Equal("1", rb1.Id);
        Assert.Null(hip.Parent);
        Assert.Equal("Skel:Hip", ab.Parent);
        Assert.True(rb1.HasMeanError);
        Assert.False(rb2.HasMeanError);

        // Attachment: prefix (RB1:Marker2 after RB2), order (WaistLFront after Hip), Parent row (Chest).
        Assert.Equal(["RB1:Marker1", "RB1:Marker2"], rb1.Markers.Select(m => m.Name).ToArray());
        Assert.Equal(["RB2:Marker1"], rb2.Markers.Select(m => m.Name).ToArray());
        Assert.Equal(["Skel:WaistLFront"], hip.Markers.Select(m => m.Name).ToArray());
        Assert.Equal(["Skel:Chest"], ab.Markers.Select(m => m.Name).ToArray());

        for (var f = 0; f < Frames; f++)
        {
            var q = rb1.Rotations[f];
            Assert.Equal(Value(f, Column("RB1", "Rotation", "X")), q.X, 12);
            Assert.Equal(Value(f, Column("RB1", "Rotation", "W")), q.W, 12);
            Assert.Equal(Value(f, Column("RB1", "Position", "Y")) / perMetre, rb1.Positions[f].Y, 12);
            Assert.Equal(Value(f, Column("RB1", "Mean Marker Error", "")) / perMetre, rb1.MeanErrorMetres[f], 6);
            Assert.Equal(Value(f, Column("Skel:Ab", "Position", "Z")) / perMetre, ab.Positions[f].Z, 12);
            var m2 = rb1.Markers[1];
            Assert.Equal(Value(f, Column("RB1:Marker2", "Position", "X")) / perMetre, m2.Positions[f].X, 12);
            Assert.Equal(Value(f, Column("RB1:Marker2", "Marker Quality", "")), m2.Quality[f], 6);
        }
        Assert.True(rb1.Markers[0].HasQuality);
        Assert.False(rb2.Markers[0].HasQuality);
        Assert.True(float.IsNaN(rb2.Markers[0].Quality[0]));
        Assert.False(rb2.Rotations[2].IsValid);
        Assert.True(rb2.Positions[2].IsValid);
        Assert.False(ab.Markers[0].Positions[0].IsValid);
        Assert.True(ab.Markers[0].Positions[1].IsValid);
    }

    [Fact]
    public void Read_Synthetic_WithoutBomAndWithLf_GivesTheSameTake()
    {
        var crlf = ReadSynthetic("Centimeters");
        var lf = MotiveCsvFile.Read(TestTakes.Utf8(BuildCsv("Centimeters").Replace("\r\n", "\n", StringComparison.Ordinal)), "lf.csv");

        TestTakes.AssertSameMarkers(crlf, lf, 0);
        Assert.Equal(crlf.RigidBodies[3].Positions, lf.RigidBodies[3].Positions);
    }

    [Fact]
    public void Read_EulerRotationInRigidBodyColumns_FailsNamingTheRotationType()
    {
        var csv = BuildCsv("Meters", rotationType: "XYZ");
        // Drop the W column of every body to look like an Euler export.
        var lines = csv.Split("\r\n");
        var keep = new List<int>();
        for (var i = 0; i < Columns.Length + 2; i++)
        {
            if (i < 2 || Columns[i - 2].Axis != "W")
            {
                keep.Add(i);
            }
        }
        for (var l = 2; l < lines.Length; l++)
        {
            var cells = lines[l].Split(',');
            if (cells.Length >= Columns.Length + 2)
            {
                lines[l] = string.Join(",", keep.Select(i => cells[i]));
            }
        }

        var ex = Assert.Throws<TakeFormatException>(() => MotiveCsvFile.Read(TestTakes.Utf8(string.Join("\r\n", lines)), "euler.csv"));

        Assert.Contains("Euler", ex.Message, StringComparison.Ordinal);
        Assert.Contains("Rotation Type 'XYZ'", ex.Message, StringComparison.Ordinal);
        Assert.Contains("euler.csv: line 7", ex.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Read_MarkersOnlyExportWithEulerRotationType_Reads()
    {
        const string csv = "Format Version,1.23,Export Frame Rate,100,Rotation Type,XYZ,Length Units,Millimeters\n\n"
            + ",Type,Marker,Marker,Marker\n,Name,A,A,A\n,ID,1,1,1\n,,Position,Position,Position\nFrame,Time (Seconds),X,Y,Z\n"
            + "5,0.0,1000,2000,3000\n";

        var take = MotiveCsvFile.Read(TestTakes.Utf8(csv), "m.csv");

        Assert.Equal(5, take.FirstFrame);
        Assert.Equal(new Core.Geometry.Vec3(1, 2, 3), take.Get(0, 0));
    }

    [Fact]
    public void Read_SemicolonDecimalCommaResave_ReadsNumbers()
    {
        const string csv = "Format Version;1,23;Export Frame Rate;119,88;Length Units;Millimeters;;;\r\n;;;;;;\r\n"
            + ";Type;Marker;Marker;Marker;;\r\n;Name;LASI;LASI;LASI;;\r\n;ID;1;1;1;;\r\n;;Position;Position;Position;;\r\n"
            + "Frame;Time (Seconds);X;Y;Z;;\r\n0;0;1234,5;-2,25;;;\r\n1;0,008342;1.5;2;3;;\r\n";

        var take = MotiveCsvFile.Read(TestTakes.Utf8(csv), "excel.csv");

        Assert.Equal(119.88, take.FrameRateHz, 9);
        Assert.False(take.IsPresent(0, 0));
        Assert.Equal(new Core.Geometry.Vec3(0.0015, 0.002, 0.003), take.Get(1, 0));
    }

    [Fact]
    public void Read_HeaderRowsInAnotherOrderAndExtraBlankLines_FoundByLabel()
    {
        const string csv = "\uFEFFFormat Version,1.23,Capture Frame Rate,50\n\n\n,Name,A,A,A\n,Type,Marker,Marker,Marker\n\n,,Position,Position,Position\n"
            + ",ID,7,7,7\nFrame,Time (Seconds),X,Y,Z\n\n0,0,1,2,3\n\n1,0.02,4,5,6\n,,,\n";

        var take = MotiveCsvFile.Read(TestTakes.Utf8(csv), "order.csv");

        Assert.Equal(50, take.FrameRateHz);
        Assert.Equal(LengthUnit.Metres, take.SourceUnit); // no Length Units: Motive's metres
        Assert.Equal(["A"], take.MarkerNames);
        Assert.Equal("7", take.MarkerIds[0]);
        Assert.Equal(2, take.FrameCount);
        Assert.Equal(new Core.Geometry.Vec3(4, 5, 6), take.Get(1, 0));
    }

    [Fact]
    public void Read_QuotedTakeNotesWithLineBreak_StaysOneCell()
    {
        const string csv = "Format Version,1.23,Take Notes,\"first line\r\nsecond, line\",Export Frame Rate,100\n\n,Type,Marker,Marker,Marker\n"
            + ",Name,A,A,A\n,,Position,Position,Position\nFrame,Time (Seconds),X,Y,Z\n0,0,1,2,3\nx,0,1,2,3\n";

        var ex = Assert.Throws<TakeFormatException>(() => MotiveCsvFile.Read(TestTakes.Utf8(csv), "notes.csv"));

        // The notes span lines 1-2, so the bad row is physical line 9.
        Assert.Contains("line 9", ex.Message, StringComparison.Ordinal);
        var good = MotiveCsvFile.Read(TestTakes.Utf8(csv.Replace("x,0,1,2,3\n", "", StringComparison.Ordinal)), "notes.csv");
        Assert.Equal("first line\r\nsecond, line", good.Metadata[1].Value);
    }
}
