using System.Globalization;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// The groups and parameters a written file carries: the source document's, minus those that
/// describe the point data, plus those rebuilt from the take (POINT:USED, SCALE, RATE, DATA_START,
/// FRAMES, UNITS, LABELS/LABELS2..., DESCRIPTIONS/DESCRIPTIONS2..., and when needed X_SCREEN/Y_SCREEN
/// and TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD). Without a source document: POINT, ANALOG
/// (USED 0) and MANUFACTURER.
/// </summary>
internal sealed class C3dParameterPlan
{
    private const int MaxGroupId = 127;
    private const int LabelBytesPerParameter = 32000;

    private C3dParameterPlan(List<C3dGroup> groups, List<C3dParameter> parameters, int dataStartIndex)
    {
        Groups = groups;
        Parameters = parameters;
        DataStartIndex = dataStartIndex;
    }

    public List<C3dGroup> Groups { get; }

    public List<C3dParameter> Parameters { get; }

    /// <summary>Index in <see cref="Parameters"/> of POINT:DATA_START (written once the section size is known).</summary>
    public int DataStartIndex { get; }

    /// <summary>Sets POINT:DATA_START.</summary>
    public void SetDataStart(int block)
    {
        var old = Parameters[DataStartIndex];
        Parameters[DataStartIndex] = C3dParameter.Int16Scalar(old.GroupId, old.Name, block, old.Description);
    }

    public static C3dParameterPlan Build(Take take, C3dDocument? doc, C3dPointMap map, LengthUnit unit, float scale)
    {
        var groups = new List<C3dGroup>();
        var parameters = new List<C3dParameter>();
        var docUp = UpAxis.Unknown;
        var hadTrial = false;
        if (doc is not null)
        {
            docUp = C3dScreenAxes.UpAxisOf(doc.Parameters.Find("POINT", "Y_SCREEN"));
            groups.AddRange(doc.Parameters.Groups);
            hadTrial = doc.Parameters.Find("TRIAL", "ACTUAL_START_FIELD") is not null
                || doc.Parameters.Find("TRIAL", "ACTUAL_END_FIELD") is not null;
        }
        var replaceScreen = take.UpAxis != UpAxis.Unknown && take.UpAxis != docUp;
        if (doc is not null)
        {
            foreach (var p in doc.Parameters.Parameters)
            {
                if (!IsReplaced(doc.Parameters.GroupName(p.GroupId), p.Name, replaceScreen))
                {
                    parameters.Add(p);
                    EnsureGroupId(groups, p.GroupId);
                }
            }
        }

        var point = EnsureGroup(groups, "POINT", "3-D point parameters");
        parameters.Add(C3dParameter.Int16Scalar(point, "USED", take.MarkerCount, "Number of points used"));
        parameters.Add(C3dParameter.SingleScalar(point, "SCALE", scale, "Point data scale factor (negative = float)"));
        parameters.Add(C3dParameter.SingleScalar(point, "RATE", (float)take.FrameRateHz, "Frame rate, Hz"));
        var dataStartIndex = parameters.Count;
        parameters.Add(C3dParameter.Int16Scalar(point, "DATA_START", 0, "First block of point and analog data"));
        parameters.Add(take.FrameCount <= ushort.MaxValue
            ? C3dParameter.Int16Scalar(point, "FRAMES", take.FrameCount, "Number of frames")
            : C3dParameter.SingleScalar(point, "FRAMES", take.FrameCount, "Number of frames"));
        parameters.Add(C3dParameter.Text(point, "UNITS", LengthUnits.Symbol(unit), "Distance unit"));
        AddStrings(parameters, point, "LABELS", take.MarkerNames, "Point labels");
        AddStrings(parameters, point, "DESCRIPTIONS", Descriptions(take, doc, map), "Point descriptions");
        if (replaceScreen)
        {
            parameters.Add(C3dParameter.Text(point, "X_SCREEN", "+X", "Lab axis along the screen's X axis"));
            parameters.Add(C3dParameter.Text(point, "Y_SCREEN", C3dScreenAxes.YScreen(take.UpAxis), "Lab axis along the screen's Y axis (up)"));
        }

        if (doc is null)
        {
            var analog = EnsureGroup(groups, "ANALOG", "Analog data parameters");
            parameters.Add(C3dParameter.Int16Scalar(analog, "USED", 0, "Number of analog channels used"));
            parameters.Add(C3dParameter.SingleScalar(analog, "RATE", (float)take.FrameRateHz, "Analog sample rate, Hz"));
            var manufacturer = EnsureGroup(groups, "MANUFACTURER", "Software that wrote the file");
            parameters.Add(C3dParameter.Text(manufacturer, "COMPANY", "MarkerRepair", string.Empty));
            parameters.Add(C3dParameter.Text(manufacturer, "SOFTWARE", "MarkerRepair", string.Empty));
            var version = typeof(C3dParameterPlan).Assembly.GetName().Version?.ToString(3) ?? "0.0.0";
            parameters.Add(C3dParameter.Text(manufacturer, "VERSION_LABEL", version, string.Empty));
        }

        var start = (long)take.FirstFrame + 1;
        var end = (long)take.FirstFrame + take.FrameCount;
        if (hadTrial || end > ushort.MaxValue || start > ushort.MaxValue)
        {
            var trial = EnsureGroup(groups, "TRIAL", "Trial parameters");
            start = Math.Max(1, start);
            end = Math.Max(start - 1, end);
            parameters.Add(C3dParameter.Int16Array(trial, "ACTUAL_START_FIELD", [(int)(start & 0xFFFF), (int)(start >> 16)], "First frame (low word, high word)"));
            parameters.Add(C3dParameter.Int16Array(trial, "ACTUAL_END_FIELD", [(int)(end & 0xFFFF), (int)(end >> 16)], "Last frame (low word, high word)"));
        }
        return new C3dParameterPlan(groups, parameters, dataStartIndex);
    }

    private static bool IsReplaced(string group, string name, bool replaceScreen)
    {
        if (string.Equals(group, "TRIAL", StringComparison.OrdinalIgnoreCase))
        {
            return name.Equals("ACTUAL_START_FIELD", StringComparison.OrdinalIgnoreCase)
                || name.Equals("ACTUAL_END_FIELD", StringComparison.OrdinalIgnoreCase);
        }
        if (!string.Equals(group, "POINT", StringComparison.OrdinalIgnoreCase))
        {
            return false;
        }
        var upper = name.ToUpperInvariant();
        return upper switch
        {
            "USED" or "SCALE" or "RATE" or "DATA_START" or "FRAMES" or "UNITS" => true,
            "X_SCREEN" or "Y_SCREEN" => replaceScreen,
            _ => IsNumbered(upper, "LABELS") || IsNumbered(upper, "DESCRIPTIONS"),
        };
    }

    /// <summary>True for BASE, BASE2, BASE3...</summary>
    private static bool IsNumbered(string name, string baseName)
    {
        if (!name.StartsWith(baseName, StringComparison.Ordinal))
        {
            return false;
        }
        var rest = name.AsSpan(baseName.Length);
        foreach (var c in rest)
        {
            if (!char.IsAsciiDigit(c))
            {
                return false;
            }
        }
        return true;
    }

    private static List<string> Descriptions(Take take, C3dDocument? doc, C3dPointMap map)
    {
        var descriptions = new List<string>(take.MarkerCount);
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var p = map.DocPoint(m);
            descriptions.Add(doc is not null && p >= 0 && p < doc.PointDescriptions.Count ? doc.PointDescriptions[p] : string.Empty);
        }
        return descriptions;
    }

    /// <summary>Adds BASE, BASE2, BASE3... each with at most 255 strings and at most ~32 kB.</summary>
    private static void AddStrings(List<C3dParameter> parameters, int group, string baseName, IReadOnlyList<string> values, string description)
    {
        var longest = 1;
        foreach (var v in values)
        {
            longest = Math.Max(longest, Math.Min(C3dParameter.MaxDimension, System.Text.Encoding.UTF8.GetByteCount(v)));
        }
        var perParameter = Math.Clamp(LabelBytesPerParameter / longest, 1, C3dParameter.MaxDimension);
        var n = 1;
        var at = 0;
        do
        {
            var count = Math.Min(perParameter, values.Count - at);
            var chunk = new string[count];
            for (var i = 0; i < count; i++)
            {
                chunk[i] = values[at + i];
            }
            var name = n == 1 ? baseName : baseName + n.ToString(CultureInfo.InvariantCulture);
            parameters.Add(C3dParameter.Strings(group, name, chunk, description));
            at += count;
            n++;
        }
        while (at < values.Count);
    }

    private static int EnsureGroup(List<C3dGroup> groups, string name, string description)
    {
        foreach (var g in groups)
        {
            if (string.Equals(g.Name, name, StringComparison.OrdinalIgnoreCase))
            {
                return g.Id;
            }
        }
        var id = 0;
        foreach (var g in groups)
        {
            id = Math.Max(id, g.Id);
        }
        id++;
        if (id > MaxGroupId)
        {
            for (id = 1; id <= MaxGroupId && HasId(groups, id); id++)
            {
            }
            if (id > MaxGroupId)
            {
                throw new InvalidOperationException("no free C3D group number (at most 127 groups)");
            }
        }
        groups.Add(new C3dGroup(id, name, description, false));
        return id;
    }

    private static void EnsureGroupId(List<C3dGroup> groups, int id)
    {
        if (!HasId(groups, id))
        {
            groups.Add(new C3dGroup(id, FormattableString.Invariant($"GROUP{id}"), string.Empty, false));
        }
    }

    private static bool HasId(List<C3dGroup> groups, int id)
    {
        foreach (var g in groups)
        {
            if (g.Id == id)
            {
                return true;
            }
        }
        return false;
    }
}
