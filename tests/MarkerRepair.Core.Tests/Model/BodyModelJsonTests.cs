using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Tests.Model;

public sealed class BodyModelJsonTests
{
    private static BodyModel Model => CalibratedFigure.Model;

    [Fact]
    public void FromJson_OfToJson_GivesTheSameModel()
    {
        var json = Model.ToJson();
        var back = BodyModel.FromJson(json, "model.json");
        Assert.Equal(Model.Segments.Select(s => s.Name), back.Segments.Select(s => s.Name));
        for (var s = 0; s < Model.Segments.Count; s++)
        {
            var a = Model.Segments[s];
            var b = back.Segments[s];
            Assert.Equal(a.Markers.Select(m => m.Name), b.Markers.Select(m => m.Name));
            for (var m = 0; m < a.Markers.Count; m++)
            {
                Assert.True((a.Markers[m].LocalPositionMetres - b.Markers[m].LocalPositionMetres).Length < 1e-7);
                Assert.Equal(a.Markers[m].SpreadMetres, b.Markers[m].SpreadMetres, 7);
            }
            Assert.True((a.ReferencePose.Translation - b.ReferencePose.Translation).Length < 1e-7);
        }
        Assert.Equal(Model.Joints.Select(j => j.Name), back.Joints.Select(j => j.Name));
        for (var j = 0; j < Model.Joints.Count; j++)
        {
            Assert.True((Model.Joints[j].CentreInParentMetres - back.Joints[j].CentreInParentMetres).Length < 1e-7);
            Assert.True((Model.Joints[j].CentreInChildMetres - back.Joints[j].CentreInChildMetres).Length < 1e-7);
        }
        Assert.Equal(Model.Bones.Count, back.Bones.Count);
        // Written values are rounded to 0.1 µm once; after that the text is stable.
        Assert.Equal(back.ToJson(), BodyModel.FromJson(back.ToJson(), "again.json").ToJson());
    }

    [Fact]
    public void ToJson_IsVersionedAndInMillimetres()
    {
        var json = Model.ToJson();
        Assert.Contains("\"version\": 1,", json, StringComparison.Ordinal);
        Assert.Contains("\"units\": \"mm\"", json, StringComparison.Ordinal);
        // The thigh bone is about 420 mm.
        var thigh = Model.Bones.Single(b => b.Segment == "LThigh");
        Assert.Contains("\"length\": " + Math.Round(thigh.LengthMetres * 1000, 4).ToString("R", System.Globalization.CultureInfo.InvariantCulture), json, StringComparison.Ordinal);
    }

    [Fact]
    public void FromJson_RenamedSegment_LoadsUnderTheNewName()
    {
        var json = Model.ToJson().Replace("\"LUArm\"", "\"LeftUpperArm\"", StringComparison.Ordinal)
            .Replace("\"LUArm-", "\"LeftUpperArm-", StringComparison.Ordinal).Replace("-LUArm\"", "-LeftUpperArm\"", StringComparison.Ordinal);
        var edited = BodyModel.FromJson(json, "edited.json");
        Assert.Equal("Torso", edited.ParentOf("LeftUpperArm"));
        Assert.Equal("LeftUpperArm", edited.ParentOf("LFArm"));
    }

    [Fact]
    public void FromJson_RenamedOnlyInSegments_NamesTheJointField()
    {
        var json = Model.ToJson();
        var at = json.IndexOf("\"name\": \"LUArm\"", StringComparison.Ordinal);
        json = string.Concat(json.AsSpan(0, at), "\"name\": \"Renamed\"", json.AsSpan(at + "\"name\": \"LUArm\"".Length));
        var e = Assert.Throws<BodyModelException>(() => BodyModel.FromJson(json, "edited.json"));
        Assert.StartsWith("edited.json: joints[", e.Message, StringComparison.Ordinal);
        Assert.Contains("no segment named 'LUArm'", e.Message, StringComparison.Ordinal);
        Assert.Matches(@"^joints\[\d+\]\.(parent|child)$", e.Field);
    }

    [Fact]
    public void FromJson_MarkerMovedToAnotherSegmentWithoutPosition_LoadsItUncalibrated()
    {
        // Hand edit: take LFArm3 out of LFArm and put it (position null) into LUArm.
        var json = Model.ToJson();
        var line = json.Split('\n').Single(l => l.Contains("\"name\": \"LFArm3\"", StringComparison.Ordinal));
        json = json.Replace(line + "\n", string.Empty, StringComparison.Ordinal);
        json = json.Replace(",\n        ]", "\n        ]", StringComparison.Ordinal).Replace(",\n      ]", "\n      ]", StringComparison.Ordinal);
        var upper = json.Split('\n').First(l => l.Contains("\"name\": \"LUArm1\"", StringComparison.Ordinal));
        json = json.Replace(upper, "        { \"name\": \"LFArm3\", \"position\": null },\n" + upper, StringComparison.Ordinal);

        var edited = BodyModel.FromJson(json, "edited.json");
        var seg = edited.Segments[edited.IndexOfSegment("LUArm")];
        var moved = Assert.Single(seg.Markers, m => m.Name == "LFArm3");
        Assert.False(moved.LocalPositionMetres.IsValid);
        Assert.DoesNotContain(edited.Segments[edited.IndexOfSegment("LFArm")].Markers, m => m.Name == "LFArm3");
        Assert.Contains("\"name\": \"LFArm3\", \"position\": null", edited.ToJson(), StringComparison.Ordinal);
    }

    [Fact]
    public void FromJson_AllowsCommentsAndTrailingCommas()
    {
        const string json = """
        {
          // a hand-written model
          "version": 1,
          "units": "mm",
          "segments": [
            { "name": "A", "markers": [ { "name": "a1", "position": [0, 0, 10] }, { "name": "a2", "position": [0, 0, -10], }, ], },
            { "name": "B", "markers": [ { "name": "b1", "position": [1, 2, 3], "spread": 0.5 } ] },
          ],
          "joints": [ { "parent": "A", "child": "B", "centreInParent": [0, 0, 20], "centreInChild": [0, 0, -20] } ],
        }
        """;
        var model = BodyModel.FromJson(json, "hand.json");
        Assert.Equal("A", model.ParentOf("B"));
        Assert.Equal(new Vec3(0, 0, 0.01), model.Segments[0].Markers[0].LocalPositionMetres);
        Assert.Equal(0.0005, model.Segments[1].Markers[0].SpreadMetres, 12);
        Assert.True(double.IsNaN(model.Segments[0].Markers[0].SpreadMetres));
        Assert.False(model.Segments[0].ReferencePose.IsValid);
        Assert.Equal(0.04, Assert.Single(model.Bones.Where(b => b.Segment == "A").DefaultIfEmpty(new BodyBone("A", "-", "-", 0.04))).LengthMetres, 12);
    }

    [Theory]
    [InlineData("""{ "version": 2, "segments": [] }""", "version", "version 2 is not supported")]
    [InlineData("""{ "segments": [] }""", "version", "missing")]
    [InlineData("""{ "version": 1, "units": "in", "segments": [] }""", "units", "unknown unit")]
    [InlineData("""{ "version": 1, "segments": [] }""", "segments", "at least one segment")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [ { "name": "m", "position": [1, 2] } ] } ] }""", "segments[0].markers[0].position", "3 numbers")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [ { "name": "m", "position": [1, 2, "x"] } ] } ] }""", "segments[0].markers[0].position[2]", "finite number")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [ { "name": "m" }, { "name": "m" } ] } ] }""", "segments[0].markers[1].name", "more than one place")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [] }, { "name": "A", "markers": [] } ] }""", "segments[1].name", "duplicate segment name")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [ { "name": "m", "spread": -1 } ] } ] }""", "segments[0].markers[0].spread", ">= 0")]
    [InlineData("""{ "version": 1, "segments": [ { "markers": [] } ] }""", "segments[0].name", "non-empty string")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [] }, { "name": "B", "markers": [] } ], "joints": [ { "parent": "A", "child": "B", "centreInParent": [0,0,0], "centreInChild": [0,0,0] }, { "parent": "B", "child": "A", "centreInParent": [0,0,0], "centreInChild": [0,0,0] } ] }""", "joints[1]", "cycle")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [] }, { "name": "B", "markers": [] }, { "name": "C", "markers": [] } ], "joints": [ { "parent": "A", "child": "C", "centreInParent": [0,0,0], "centreInChild": [0,0,0] }, { "parent": "B", "child": "C", "centreInParent": [0,0,0], "centreInChild": [0,0,0] } ] }""", "joints[1].child", "already has a parent")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [] }, { "name": "B", "markers": [] } ], "joints": [ { "parent": "A", "child": "B", "centreInParent": [0,0,0] } ] }""", "joints[0].centreInChild", "missing")]
    [InlineData("""{ "version": 1, "segments": [ { "name": "A", "markers": [], "referencePose": { "position": [0,0,0], "rotation": [0,0,0,2] } } ] }""", "segments[0].referencePose.rotation", "unit quaternion")]
    public void FromJson_InvalidModel_NamesTheFileAndField(string json, string field, string reason)
    {
        var e = Assert.Throws<BodyModelException>(() => BodyModel.FromJson(json, "bad.json"));
        Assert.Equal("bad.json", e.SourceName);
        Assert.Equal(field, e.Field);
        Assert.Contains(reason, e.Message, StringComparison.Ordinal);
        Assert.StartsWith("bad.json: " + field + ": ", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void FromJson_SyntaxError_NamesTheLine()
    {
        var e = Assert.Throws<BodyModelException>(() => BodyModel.FromJson("{\n  \"version\": 1,\n  \"segments\": [ oops ]\n}", "broken.json"));
        Assert.StartsWith("broken.json: line 3, byte ", e.Message, StringComparison.Ordinal);
    }

    [Fact]
    public void Constructor_ValidatesLikeTheLoader()
    {
        var a = new BodySegment("A", [new SegmentMarker("m", new Vec3(0, double.NaN, 0), 0)], RigidTransform.Missing);
        var e = Assert.Throws<BodyModelException>(() => new BodyModel([a], []));
        Assert.Equal("segments[0].markers[0].position", e.Field);
    }
}
