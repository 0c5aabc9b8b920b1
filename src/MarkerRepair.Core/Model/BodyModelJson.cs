using System.Globalization;
using System.Text;
using System.Text.Encodings.Web;
using System.Text.Json;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Model;

/// <summary>
/// The body model file: JSON, version 1, millimetres.
/// <code>
/// {
///   "version": 1,
///   "units": "mm",
///   "calibration": { "frameRateHz": 120, "framesUsed": 4000, "segmentThreshold": 3.1 },
///   "segments": [
///     { "name": "Pelvis",
///       "referencePose": { "position": [x, y, z], "rotation": [qx, qy, qz, qw] },
///       "markers": [ { "name": "LASI", "position": [x, y, z], "spread": 0.8 } ] } ],
///   "joints": [ { "name": "Pelvis-LThigh", "parent": "Pelvis", "child": "LThigh",
///                 "centreInParent": [x, y, z], "centreInChild": [x, y, z], "residual": 2.0 } ],
///   "bones": [ { "segment": "LThigh", "from": "Pelvis-LThigh", "to": "LThigh-LShank", "length": 410.2 } ]
/// }
/// </code>
/// Marker positions and joint centres are in each segment's local frame; "bones" and joint names
/// are written for reading and ignored on load (recomputed).
/// </summary>
internal static class BodyModelJson
{
    private const double MetresPerMm = 0.001;

    public static string Write(BodyModel model)
    {
        var sb = new StringBuilder();
        sb.Append("{\n");
        sb.Append("  \"version\": ").Append(BodyModel.FormatVersion.ToString(CultureInfo.InvariantCulture)).Append(",\n");
        sb.Append("  \"units\": \"mm\",\n");
        sb.Append("  \"description\": ").Append(Quote("MarkerRepair body model. Marker positions and joint centres are in each segment's local frame (origin at its marker centroid, the take's axes at its reference frame), in millimetres. To move a marker to another segment, move its entry and set its position to null (it is then learned again). Bones are derived from the joints.")).Append(",\n");
        if (model.Calibration is { } cal)
        {
            sb.Append("  \"calibration\": { \"frameRateHz\": ").Append(Num(cal.FrameRateHz, 6))
              .Append(", \"framesUsed\": ").Append(cal.FramesUsed.ToString(CultureInfo.InvariantCulture))
              .Append(", \"segmentThreshold\": ").Append(Mm(cal.SegmentThresholdMetres)).Append(" },\n");
        }
        sb.Append("  \"segments\": [");
        for (var s = 0; s < model.Segments.Count; s++)
        {
            var seg = model.Segments[s];
            sb.Append(s == 0 ? "\n" : ",\n");
            sb.Append("    {\n      \"name\": ").Append(Quote(seg.Name)).Append(",\n");
            if (seg.ReferencePose.IsValid)
            {
                var q = seg.ReferencePose.Rotation;
                sb.Append("      \"referencePose\": { \"position\": ").Append(MmVector(seg.ReferencePose.Translation))
                  .Append(", \"rotation\": [").Append(Num(q.X, 9)).Append(", ").Append(Num(q.Y, 9)).Append(", ")
                  .Append(Num(q.Z, 9)).Append(", ").Append(Num(q.W, 9)).Append("] },\n");
            }
            sb.Append("      \"markers\": [");
            for (var m = 0; m < seg.Markers.Count; m++)
            {
                var mk = seg.Markers[m];
                sb.Append(m == 0 ? "\n" : ",\n");
                sb.Append("        { \"name\": ").Append(Quote(mk.Name))
                  .Append(", \"position\": ").Append(mk.LocalPositionMetres.IsValid ? MmVector(mk.LocalPositionMetres) : "null");
                if (!double.IsNaN(mk.SpreadMetres))
                {
                    sb.Append(", \"spread\": ").Append(Mm(mk.SpreadMetres));
                }
                sb.Append(" }");
            }
            sb.Append(seg.Markers.Count == 0 ? "]\n    }" : "\n      ]\n    }");
        }
        sb.Append(model.Segments.Count == 0 ? "],\n" : "\n  ],\n");
        sb.Append("  \"joints\": [");
        for (var j = 0; j < model.Joints.Count; j++)
        {
            var joint = model.Joints[j];
            sb.Append(j == 0 ? "\n" : ",\n");
            sb.Append("    { \"name\": ").Append(Quote(joint.Name))
              .Append(", \"parent\": ").Append(Quote(joint.Parent))
              .Append(", \"child\": ").Append(Quote(joint.Child))
              .Append(",\n      \"centreInParent\": ").Append(MmVector(joint.CentreInParentMetres))
              .Append(", \"centreInChild\": ").Append(MmVector(joint.CentreInChildMetres));
            if (!double.IsNaN(joint.ResidualMetres))
            {
                sb.Append(", \"residual\": ").Append(Mm(joint.ResidualMetres));
            }
            sb.Append(" }");
        }
        sb.Append(model.Joints.Count == 0 ? "],\n" : "\n  ],\n");
        sb.Append("  \"bones\": [");
        for (var b = 0; b < model.Bones.Count; b++)
        {
            var bone = model.Bones[b];
            sb.Append(b == 0 ? "\n" : ",\n");
            sb.Append("    { \"segment\": ").Append(Quote(bone.Segment))
              .Append(", \"from\": ").Append(Quote(bone.FromJoint))
              .Append(", \"to\": ").Append(Quote(bone.ToJoint))
              .Append(", \"length\": ").Append(Mm(bone.LengthMetres)).Append(" }");
        }
        sb.Append(model.Bones.Count == 0 ? "]\n" : "\n  ]\n");
        sb.Append("}\n");
        return sb.ToString();
    }

    public static BodyModel Read(string json, string source)
    {
        ArgumentNullException.ThrowIfNull(json);
        ArgumentNullException.ThrowIfNull(source);
        JsonDocument doc;
        try
        {
            doc = JsonDocument.Parse(json, new JsonDocumentOptions { AllowTrailingCommas = true, CommentHandling = JsonCommentHandling.Skip });
        }
        catch (JsonException e)
        {
            var where = e.LineNumber is long line
                ? string.Create(CultureInfo.InvariantCulture, $"line {line + 1}, byte {(e.BytePositionInLine ?? 0) + 1}")
                : "$";
            throw new BodyModelException(source, where, "not valid JSON: " + e.Message, e);
        }
        using (doc)
        {
            var root = doc.RootElement;
            if (root.ValueKind != JsonValueKind.Object)
            {
                throw new BodyModelException(source, "$", "the model must be a JSON object");
            }
            if (!root.TryGetProperty("version", out var version) || version.ValueKind != JsonValueKind.Number || !version.TryGetInt32(out var v))
            {
                throw new BodyModelException(source, "version", "missing or not an integer (this build reads version 1)");
            }
            if (v != BodyModel.FormatVersion)
            {
                throw new BodyModelException(source, "version", $"version {v.ToString(CultureInfo.InvariantCulture)} is not supported (this build reads version {BodyModel.FormatVersion.ToString(CultureInfo.InvariantCulture)})");
            }
            var scale = MetresPerMm;
            if (root.TryGetProperty("units", out var units))
            {
                scale = units.ValueKind == JsonValueKind.String ? units.GetString() switch
                {
                    "mm" => 0.001,
                    "m" => 1.0,
                    "cm" => 0.01,
                    _ => throw new BodyModelException(source, "units", $"unknown unit '{units.GetString()}' (mm, cm or m)"),
                } : throw new BodyModelException(source, "units", "must be a string: mm, cm or m");
            }
            CalibrationSummary? calibration = null;
            if (root.TryGetProperty("calibration", out var cal) && cal.ValueKind == JsonValueKind.Object)
            {
                calibration = new CalibrationSummary(
                    OptionalNumber(cal, "frameRateHz", "calibration.frameRateHz", source, double.NaN),
                    (int)OptionalNumber(cal, "framesUsed", "calibration.framesUsed", source, 0),
                    OptionalNumber(cal, "segmentThreshold", "calibration.segmentThreshold", source, double.NaN) * scale);
            }

            var segments = new List<BodySegment>();
            var segs = RequiredArray(root, "segments", "segments", source);
            var s = 0;
            foreach (var seg in segs.EnumerateArray())
            {
                var path = $"segments[{s.ToString(CultureInfo.InvariantCulture)}]";
                if (seg.ValueKind != JsonValueKind.Object)
                {
                    throw new BodyModelException(source, path, "a segment must be an object");
                }
                var name = RequiredString(seg, "name", path + ".name", source);
                var pose = RigidTransform.Missing;
                if (seg.TryGetProperty("referencePose", out var rp) && rp.ValueKind != JsonValueKind.Null)
                {
                    if (rp.ValueKind != JsonValueKind.Object)
                    {
                        throw new BodyModelException(source, path + ".referencePose", "must be an object with position and rotation");
                    }
                    var position = Vector(rp, "position", path + ".referencePose.position", source, required: true) * scale;
                    var rotation = Quaternion(rp, path + ".referencePose.rotation", source);
                    pose = new RigidTransform(rotation, position);
                }
                var markers = new List<SegmentMarker>();
                var mks = RequiredArray(seg, "markers", path + ".markers", source);
                var m = 0;
                foreach (var mk in mks.EnumerateArray())
                {
                    var mpath = $"{path}.markers[{m.ToString(CultureInfo.InvariantCulture)}]";
                    if (mk.ValueKind != JsonValueKind.Object)
                    {
                        throw new BodyModelException(source, mpath, "a marker must be an object");
                    }
                    var mname = RequiredString(mk, "name", mpath + ".name", source);
                    var local = Vector(mk, "position", mpath + ".position", source, required: false);
                    if (local.IsValid)
                    {
                        local *= scale;
                    }
                    var spread = OptionalNumber(mk, "spread", mpath + ".spread", source, double.NaN);
                    if (spread < 0)
                    {
                        throw new BodyModelException(source, mpath + ".spread", "must be >= 0");
                    }
                    markers.Add(new SegmentMarker(mname, local, spread * scale));
                    m++;
                }
                segments.Add(new BodySegment(name, markers, pose));
                s++;
            }

            var joints = new List<BodyJoint>();
            if (root.TryGetProperty("joints", out var js) && js.ValueKind != JsonValueKind.Null)
            {
                if (js.ValueKind != JsonValueKind.Array)
                {
                    throw new BodyModelException(source, "joints", "must be an array");
                }
                var j = 0;
                foreach (var joint in js.EnumerateArray())
                {
                    var path = $"joints[{j.ToString(CultureInfo.InvariantCulture)}]";
                    if (joint.ValueKind != JsonValueKind.Object)
                    {
                        throw new BodyModelException(source, path, "a joint must be an object");
                    }
                    joints.Add(new BodyJoint(
                        RequiredString(joint, "parent", path + ".parent", source),
                        RequiredString(joint, "child", path + ".child", source),
                        Vector(joint, "centreInParent", path + ".centreInParent", source, required: true) * scale,
                        Vector(joint, "centreInChild", path + ".centreInChild", source, required: true) * scale,
                        OptionalNumber(joint, "residual", path + ".residual", source, double.NaN) * scale));
                    j++;
                }
            }
            return new BodyModel(segments, joints, calibration, source);
        }
    }

    private static JsonElement RequiredArray(JsonElement obj, string name, string path, string source)
    {
        if (!obj.TryGetProperty(name, out var e) || e.ValueKind != JsonValueKind.Array)
        {
            throw new BodyModelException(source, path, "missing or not an array");
        }
        return e;
    }

    private static string RequiredString(JsonElement obj, string name, string path, string source)
    {
        if (!obj.TryGetProperty(name, out var e) || e.ValueKind != JsonValueKind.String || string.IsNullOrWhiteSpace(e.GetString()))
        {
            throw new BodyModelException(source, path, "missing or not a non-empty string");
        }
        return e.GetString()!;
    }

    private static double OptionalNumber(JsonElement obj, string name, string path, string source, double fallback)
    {
        if (!obj.TryGetProperty(name, out var e) || e.ValueKind == JsonValueKind.Null)
        {
            return fallback;
        }
        if (e.ValueKind != JsonValueKind.Number || !e.TryGetDouble(out var d) || !double.IsFinite(d))
        {
            throw new BodyModelException(source, path, "must be a finite number");
        }
        return d;
    }

    private static Vec3 Vector(JsonElement obj, string name, string path, string source, bool required)
    {
        if (!obj.TryGetProperty(name, out var e) || e.ValueKind == JsonValueKind.Null)
        {
            return required ? throw new BodyModelException(source, path, "missing: needs [x, y, z]") : Vec3.Missing;
        }
        Span<double> c = stackalloc double[3];
        ReadNumbers(e, c, path, source);
        return new Vec3(c[0], c[1], c[2]);
    }

    private static Quat Quaternion(JsonElement obj, string path, string source)
    {
        if (!obj.TryGetProperty("rotation", out var e))
        {
            throw new BodyModelException(source, path, "missing: needs [qx, qy, qz, qw]");
        }
        Span<double> c = stackalloc double[4];
        ReadNumbers(e, c, path, source);
        var q = new Quat(c[0], c[1], c[2], c[3]);
        var norm = Math.Sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
        if (Math.Abs(norm - 1) > 1e-3)
        {
            throw new BodyModelException(source, path, "not a unit quaternion [qx, qy, qz, qw]");
        }
        return q.Normalized();
    }

    private static void ReadNumbers(JsonElement e, Span<double> into, string path, string source)
    {
        if (e.ValueKind != JsonValueKind.Array || e.GetArrayLength() != into.Length)
        {
            throw new BodyModelException(source, path, $"needs an array of {into.Length.ToString(CultureInfo.InvariantCulture)} numbers");
        }
        var i = 0;
        foreach (var x in e.EnumerateArray())
        {
            if (x.ValueKind != JsonValueKind.Number || !x.TryGetDouble(out var d) || !double.IsFinite(d))
            {
                throw new BodyModelException(source, $"{path}[{i.ToString(CultureInfo.InvariantCulture)}]", "must be a finite number");
            }
            into[i++] = d;
        }
    }

    private static string Quote(string s) => "\"" + JsonEncodedText.Encode(s, JavaScriptEncoder.UnsafeRelaxedJsonEscaping).ToString() + "\"";

    private static string Mm(double metres) => Num(metres / MetresPerMm, 4);

    private static string MmVector(Vec3 v) => "[" + Mm(v.X) + ", " + Mm(v.Y) + ", " + Mm(v.Z) + "]";

    private static string Num(double value, int decimals)
    {
        var r = Math.Round(value, decimals);
        return (r == 0 ? 0.0 : r).ToString("R", CultureInfo.InvariantCulture);
    }
}
