using System.Globalization;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Evaluation;

/// <summary>
/// Groups a take's markers into body segments: by name for the Plug-in Gait / Conventional 39 set
/// (LFHD, C7, LASI, LTHI...) and for Motive's Baseline set (HeadTop, WaistLFront, LKneeOut...), with
/// or without an asset prefix (<c>Derrick:</c>, <c>Skeleton:</c>); otherwise by clustering markers whose
/// mutual distances vary least over the take. Both name tables use the same 13 segments (Pelvis,
/// Thorax, Head, L/R UpperArm, L/R Forearm with the hand, L/R Thigh, L/R Shank, L/R Foot).
/// Stateless; thread-safe.
/// </summary>
public static class MarkerGrouping
{
    /// <summary>Segment names of the name tables, in the order groups are returned.</summary>
    public static IReadOnlyList<string> SegmentOrder { get; } =
        ["Pelvis", "Thorax", "Head", "LUpperArm", "LForearm", "RUpperArm", "RForearm", "LThigh", "LShank", "LFoot", "RThigh", "RShank", "RFoot"];

    private static readonly Dictionary<string, string> Table = BuildTable();

    /// <summary>The segment a marker label belongs to by the name tables (prefix up to the last ':' and
    /// surrounding blanks ignored, case-insensitive), or null when the name is not known.</summary>
    public static string? SegmentOf(string markerName)
    {
        ArgumentNullException.ThrowIfNull(markerName);
        return Table.TryGetValue(BaseName(markerName), out var segment) ? segment : null;
    }

    /// <summary>Groups the markers whose names are known (others are left out). Markers of different
    /// prefixes (subjects) go to different groups, named <c>prefix:Segment</c> when there is more than one
    /// prefix. Groups come in <see cref="SegmentOrder"/>, per prefix in order of first appearance.</summary>
    public static IReadOnlyList<MarkerGroup> ByName(IReadOnlyList<string> markerNames)
    {
        ArgumentNullException.ThrowIfNull(markerNames);
        var prefixes = new List<string>();
        var members = new Dictionary<(string Prefix, string Segment), List<int>>();
        for (var m = 0; m < markerNames.Count; m++)
        {
            var segment = SegmentOf(markerNames[m]);
            if (segment is null)
            {
                continue;
            }
            var prefix = Prefix(markerNames[m]);
            if (!prefixes.Contains(prefix))
            {
                prefixes.Add(prefix);
            }
            if (!members.TryGetValue((prefix, segment), out var list))
            {
                list = [];
                members.Add((prefix, segment), list);
            }
            list.Add(m);
        }
        var groups = new List<MarkerGroup>();
        foreach (var prefix in prefixes)
        {
            foreach (var segment in SegmentOrder)
            {
                if (members.TryGetValue((prefix, segment), out var list))
                {
                    groups.Add(new MarkerGroup(prefixes.Count > 1 ? prefix + segment : segment, list.AsReadOnly()));
                }
            }
        }
        return groups;
    }

    /// <summary>
    /// Clusters markers into rigid groups: the spread over the take of the distance between two markers
    /// (a robust standard deviation, interquartile range / 1.349, over up to 1500 frames sampled evenly
    /// where both are present) is their dissimilarity; average-linkage agglomeration merges groups up to <paramref name="maxSpreadMm"/>
    /// millimetres, and the dendrogram is cut at its largest relative jump in merge height (the break
    /// between rigid pairs, whose distances vary by noise and skin motion, and pairs across a joint).
    /// Groups named <c>cluster1</c>, <c>cluster2</c>... in order of their first marker; a marker that fits
    /// nowhere is a group of its own.
    /// </summary>
    public static IReadOnlyList<MarkerGroup> ByDistanceVariance(Take take, double maxSpreadMm = 20)
    {
        ArgumentNullException.ThrowIfNull(take);
        if (!(maxSpreadMm > 0))
        {
            throw new ArgumentOutOfRangeException(nameof(maxSpreadMm), maxSpreadMm, "must be positive");
        }
        var spread = DistanceSpreadMm(take);
        return Cluster(spread, take.MarkerCount, maxSpreadMm);
    }

    /// <summary>
    /// The grouping <see cref="Evaluator"/> uses when none is given: by name when at least half of the
    /// markers have known names (each unknown marker joins the group whose distances to it vary least, if
    /// under 10 mm on average, else stands alone), otherwise <see cref="ByDistanceVariance"/>.
    /// </summary>
    public static IReadOnlyList<MarkerGroup> Resolve(Take take)
    {
        ArgumentNullException.ThrowIfNull(take);
        const double maxSpreadMm = 10;
        var byName = ByName(take.MarkerNames);
        var known = 0;
        foreach (var g in byName)
        {
            known += g.Markers.Count;
        }
        if (known * 2 < take.MarkerCount)
        {
            return ByDistanceVariance(take);
        }
        if (known == take.MarkerCount)
        {
            return byName;
        }
        var spread = DistanceSpreadMm(take);
        var n = take.MarkerCount;
        var lists = new List<List<int>>();
        var names = new List<string>();
        foreach (var g in byName)
        {
            lists.Add([.. g.Markers]);
            names.Add(g.Name);
        }
        var assigned = new bool[n];
        foreach (var g in byName)
        {
            foreach (var m in g.Markers)
            {
                assigned[m] = true;
            }
        }
        var originalCount = lists.Count;
        for (var m = 0; m < n; m++)
        {
            if (assigned[m])
            {
                continue;
            }
            var best = -1;
            var bestSpread = double.PositiveInfinity;
            for (var g = 0; g < originalCount; g++)
            {
                var sum = 0.0;
                foreach (var other in byName[g].Markers)
                {
                    sum += spread[m * n + other];
                }
                var mean = sum / byName[g].Markers.Count;
                if (mean < bestSpread)
                {
                    bestSpread = mean;
                    best = g;
                }
            }
            if (best >= 0 && bestSpread < maxSpreadMm)
            {
                lists[best].Add(m);
            }
            else
            {
                lists.Add([m]);
                names.Add(BaseName(take.MarkerNames[m]));
            }
        }
        var result = new List<MarkerGroup>(lists.Count);
        for (var g = 0; g < lists.Count; g++)
        {
            lists[g].Sort();
            result.Add(new MarkerGroup(names[g], lists[g].AsReadOnly()));
        }
        return result;
    }

    /// <summary>A robust standard deviation of each pair's distance in millimetres (interquartile range
    /// / 1.349, so that brief mis-tracks, spikes and swaps barely count), <c>[a * n + b]</c>, over up to
    /// <paramref name="maxFrames"/> frames sampled evenly where both markers are present; +infinity for pairs
    /// seen together in fewer than 10 sampled frames; 0 on the diagonal.</summary>
    internal static double[] DistanceSpreadMm(Take take, int maxFrames = 1500)
    {
        var n = take.MarkerCount;
        var step = Math.Max(1, (take.FrameCount + maxFrames - 1) / maxFrames);
        var sampled = (take.FrameCount + step - 1) / step;
        var pairs = n * (n - 1) / 2;
        var distances = new float[(long)pairs * sampled];
        var count = new int[pairs];
        for (var f = 0; f < take.FrameCount; f += step)
        {
            var row = take.Frame(f);
            var pair = 0;
            for (var a = 0; a < n; a++)
            {
                var valid = row[a].IsValid;
                for (var b = a + 1; b < n; b++, pair++)
                {
                    if (valid && row[b].IsValid)
                    {
                        distances[(long)pair * sampled + count[pair]++] = (float)((row[a] - row[b]).Length * 1000.0);
                    }
                }
            }
        }
        var spread = new double[n * n];
        var p = 0;
        for (var a = 0; a < n; a++)
        {
            for (var b = a + 1; b < n; b++, p++)
            {
                double s;
                if (count[p] < 10)
                {
                    s = double.PositiveInfinity;
                }
                else
                {
                    var values = distances.AsSpan((int)((long)p * sampled), count[p]);
                    values.Sort();
                    s = (Quantile(values, 0.75) - Quantile(values, 0.25)) / 1.349;
                }
                spread[a * n + b] = s;
                spread[b * n + a] = s;
            }
        }
        return spread;
    }

    private static double Quantile(ReadOnlySpan<float> sorted, double q)
    {
        var h = (sorted.Length - 1) * q;
        var lo = (int)Math.Floor(h);
        var hi = Math.Min(lo + 1, sorted.Length - 1);
        return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
    }

    private static List<MarkerGroup> Cluster(double[] spread, int n, double maxSpreadMm)
    {
        // Average linkage with the Lance-Williams update d(k, i+j) = (ni d(k,i) + nj d(k,j)) / (ni + nj),
        // run to the end (or to maxSpreadMm); its merge heights never decrease.
        var linkage = (double[])spread.Clone();
        var size = new int[n];
        var alive = new bool[n];
        for (var i = 0; i < n; i++)
        {
            size[i] = 1;
            alive[i] = true;
        }
        var merges = new List<(int Into, int From, double Height)>();
        while (true)
        {
            var bi = -1;
            var bj = -1;
            var best = double.PositiveInfinity;
            for (var i = 0; i < n; i++)
            {
                if (!alive[i])
                {
                    continue;
                }
                for (var j = i + 1; j < n; j++)
                {
                    if (alive[j] && linkage[i * n + j] < best)
                    {
                        best = linkage[i * n + j];
                        bi = i;
                        bj = j;
                    }
                }
            }
            if (bi < 0 || !(best < maxSpreadMm))
            {
                break;
            }
            for (var k = 0; k < n; k++)
            {
                if (!alive[k] || k == bi || k == bj)
                {
                    continue;
                }
                var merged = (size[bi] * linkage[k * n + bi] + size[bj] * linkage[k * n + bj]) / (size[bi] + size[bj]);
                linkage[k * n + bi] = merged;
                linkage[bi * n + k] = merged;
            }
            size[bi] += size[bj];
            alive[bj] = false;
            merges.Add((bi, bj, best));
        }

        // Cut the dendrogram at its natural break: keep the merges below the largest relative jump in
        // height (heights under 0.5 mm count as 0.5 mm: noise-free rigid pairs).
        const double floorMm = 0.5;
        var keep = merges.Count;
        var bestRatio = 0.0;
        for (var k = 1; k <= merges.Count; k++)
        {
            var next = k < merges.Count ? merges[k].Height : maxSpreadMm;
            var ratio = next / Math.Max(merges[k - 1].Height, floorMm);
            if (ratio > bestRatio)
            {
                bestRatio = ratio;
                keep = k;
            }
        }

        var members = new List<int>[n];
        for (var i = 0; i < n; i++)
        {
            members[i] = [i];
        }
        for (var k = 0; k < keep; k++)
        {
            members[merges[k].Into].AddRange(members[merges[k].From]);
            members[merges[k].From].Clear();
        }
        var groups = new List<List<int>>();
        foreach (var m in members)
        {
            if (m.Count > 0)
            {
                m.Sort();
                groups.Add(m);
            }
        }
        groups.Sort(static (a, b) => a[0].CompareTo(b[0]));
        var result = new List<MarkerGroup>(groups.Count);
        for (var g = 0; g < groups.Count; g++)
        {
            result.Add(new MarkerGroup("cluster" + (g + 1).ToString(CultureInfo.InvariantCulture), groups[g].AsReadOnly()));
        }
        return result;
    }

    private static string BaseName(string markerName)
    {
        var colon = markerName.LastIndexOf(':');
        return (colon >= 0 ? markerName[(colon + 1)..] : markerName).Trim();
    }

    private static string Prefix(string markerName)
    {
        var colon = markerName.LastIndexOf(':');
        return colon >= 0 ? markerName[..(colon + 1)].Trim() : string.Empty;
    }

    private static Dictionary<string, string> BuildTable()
    {
        var t = new Dictionary<string, string>(StringComparer.OrdinalIgnoreCase);
        void Mid(string segment, params string[] names)
        {
            foreach (var name in names)
            {
                Put(t, name, segment);
            }
        }
        void Sided(string segment, params string[] bases)
        {
            foreach (var b in bases)
            {
                Put(t, "L" + b, "L" + segment);
                Put(t, "R" + b, "R" + segment);
            }
        }

        // Plug-in Gait / Conventional 39 (Vicon, OptiTrack "Conventional" sets).
        Mid("Head", "LFHD", "RFHD", "LBHD", "RBHD");
        Mid("Thorax", "C7", "T10", "CLAV", "STRN", "RBAK", "LBAK");
        Mid("Pelvis", "LASI", "RASI", "LPSI", "RPSI", "SACR");
        Sided("UpperArm", "SHO", "UPA", "ELB", "ELM");
        Sided("Forearm", "FRM", "WRA", "WRB", "FIN");
        Sided("Thigh", "THI", "KNE", "KNM");
        Sided("Shank", "TIB", "ANK", "MED");
        Sided("Foot", "HEE", "TOE");

        // Motive Baseline (and its common variants).
        Mid("Pelvis", "WaistLFront", "WaistRFront", "WaistLBack", "WaistRBack", "WaistBack", "WaistCFront", "WaistCBack", "WaistL", "WaistR");
        Mid("Thorax", "BackTop", "BackLeft", "BackRight", "BackL", "BackR", "BackMiddle", "BackLow", "Chest", "ChestTop", "SpineTop");
        Mid("Head", "HeadTop", "HeadFront", "HeadSide", "HeadLeft", "HeadRight", "HeadL", "HeadR", "HeadBack");
        Sided("UpperArm", "ShoulderTop", "ShoulderBack", "UArmHigh", "UArmLow", "UArm", "Arm", "ElbowOut", "ElbowIn", "Elbow");
        Sided("Forearm", "FArm", "Forearm", "WristOut", "WristIn", "Wrist", "HandOut", "HandIn", "Hand");
        Sided("Thigh", "Thigh", "ThighFront", "ThighOut", "KneeOut", "KneeIn", "Knee");
        Sided("Shank", "Shin", "ShinFront", "Shank", "AnkleOut", "AnkleIn", "Ankle");
        Sided("Foot", "Heel", "HeelBack", "ToeOut", "ToeIn", "ToeTip", "Toe", "ForefootIn", "ForefootOut");
        return t;
    }

    private static void Put(Dictionary<string, string> table, string name, string segment)
    {
        // PiG and Motive spellings may coincide ignoring case (LTOE, LToe): fine when they agree.
        if (table.TryGetValue(name, out var existing) && existing != segment)
        {
            throw new InvalidOperationException($"marker name {name} mapped to both {existing} and {segment}");
        }
        table[name] = segment;
    }
}
