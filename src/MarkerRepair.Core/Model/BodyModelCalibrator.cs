using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Model;

/// <summary>The steps of <see cref="BodyModel.Calibrate"/>: sample, segment, template, joints, tree, names.</summary>
internal static class BodyModelCalibrator
{
    public static BodyModel Calibrate(Take take, CalibrationOptions options)
    {
        ArgumentNullException.ThrowIfNull(take);
        ArgumentNullException.ThrowIfNull(options);
        if (take.FrameCount == 0 || take.MarkerCount == 0)
        {
            throw new ArgumentException("the take has no frames or no markers to calibrate from", nameof(take));
        }
        if (options.MaxFrames < 10)
        {
            throw new ArgumentOutOfRangeException(nameof(options), options.MaxFrames, "MaxFrames must be at least 10");
        }
        var frames = SampleFrames(take.FrameCount, options.MaxFrames);

        // 1. Groups: given, or found from the distance statistics.
        List<int[]> groups;
        List<string?> givenNames;
        double threshold;
        if (options.Groups is { } fixedGroups)
        {
            (groups, givenNames) = ResolveGroups(take, fixedGroups);
            threshold = double.NaN;
        }
        else
        {
            var stats = PairwiseDistanceStatistics.Compute(take, frames);
            var eligible = new bool[take.MarkerCount];
            for (var i = 0; i < take.MarkerCount; i++)
            {
                var seen = 0;
                foreach (var f in frames)
                {
                    if (take.Get(f, i).IsValid)
                    {
                        seen++;
                    }
                }
                eligible[i] = seen >= options.MinCommonFrames;
            }
            var result = MarkerSegmentation.Segment(stats, eligible, options);
            threshold = result.ThresholdMetres;
            groups = [];
            givenNames = [];
            for (var g = 0; g < result.GroupCount; g++)
            {
                var members = new List<int>();
                for (var i = 0; i < take.MarkerCount; i++)
                {
                    if (result.GroupOfMarker[i] == g)
                    {
                        members.Add(i);
                    }
                }
                groups.Add([.. members]);
                givenNames.Add(null);
            }
        }

        // 2. Marker model per segment.
        var cals = new SegmentCalibration[groups.Count];
        for (var g = 0; g < groups.Count; g++)
        {
            cals[g] = SegmentCalibrator.Calibrate(take, groups[g], frames);
        }

        // 3. Joint candidates between posable segments (SCoRE), then the tree.
        var estimates = new Dictionary<(int, int), JointCentreEstimate>();
        var edges = new List<(int A, int B, double Weight)>();
        for (var a = 0; a < cals.Length; a++)
        {
            if (!cals[a].Posable)
            {
                continue;
            }
            for (var b = a + 1; b < cals.Length; b++)
            {
                if (!cals[b].Posable)
                {
                    continue;
                }
                if (JointCentreEstimator.TryEstimate(cals[a].Poses, cals[b].Poses, options.MinRelativeRotationRadians, out var est)
                    && est.RmsResidualMetres <= options.MaxJointResidualMetres)
                {
                    estimates[(a, b)] = est;
                    edges.Add((a, b, est.RmsResidualMetres));
                }
            }
        }
        var parent = SkeletonTopology.Build(cals.Length, edges);

        // 3b. Segments with one or two markers hang from a posed segment by a sphere fit, in rounds: a pair
        // with its joint is posable in turn (two markers and the joint), so a chain of pairs attaches too.
        var posed = new bool[cals.Length];
        for (var g = 0; g < cals.Length; g++)
        {
            posed[g] = cals[g].Posable;
        }
        var attached = AttachSmallSegments(take, frames, cals, posed, parent, options);

        // 4. Names and the model.
        var names = NameSegments(take, groups, givenNames);
        var segments = new List<BodySegment>(groups.Count);
        for (var g = 0; g < groups.Count; g++)
        {
            var markers = new List<SegmentMarker>(groups[g].Length);
            for (var i = 0; i < groups[g].Length; i++)
            {
                markers.Add(new SegmentMarker(take.MarkerNames[groups[g][i]], cals[g].Template[i], cals[g].Spread[i]));
            }
            segments.Add(new BodySegment(names[g], markers, cals[g].ReferencePose));
        }
        var joints = new List<BodyJoint>();
        for (var c = 0; c < cals.Length; c++)
        {
            var p = parent[c];
            if (p < 0)
            {
                continue;
            }
            Vec3 inParent, inChild;
            JointCentreEstimate est;
            if (attached.TryGetValue(c, out var sphere))
            {
                est = sphere;
                inParent = sphere.CentreInA;
                inChild = sphere.CentreInB;
            }
            else
            {
                est = p < c ? estimates[(p, c)] : estimates[(c, p)];
                inParent = p < c ? est.CentreInA : est.CentreInB;
                inChild = p < c ? est.CentreInB : est.CentreInA;
            }
            joints.Add(new BodyJoint(names[p], names[c], inParent, inChild, est.RmsResidualMetres));
        }
        return new BodyModel(segments, joints, new CalibrationSummary(take.FrameRateHz, frames.Length, threshold));
    }

    private static Dictionary<int, JointCentreEstimate> AttachSmallSegments(Take take, int[] frames, SegmentCalibration[] cals, bool[] posed, int[] parent, CalibrationOptions options)
    {
        var attached = new Dictionary<int, JointCentreEstimate>();
        while (true)
        {
            var bestChild = -1;
            var bestParent = -1;
            JointCentreEstimate best = default;
            var bestReference = -1;
            for (var c = 0; c < cals.Length; c++)
            {
                if (cals[c].Posable || attached.ContainsKey(c) || cals[c].Markers.Length is < 1 or > 2)
                {
                    continue;
                }
                for (var p = 0; p < cals.Length; p++)
                {
                    if (!posed[p] || p == c)
                    {
                        continue;
                    }
                    // Fit on a copy: a successful fit re-makes the child's template.
                    var trial = Copy(cals[c], frames.Length);
                    if (SphereJointEstimator.TryEstimate(take, frames, cals[p], trial, out var est, out var reference)
                        && est.RmsResidualMetres <= options.MaxJointResidualMetres
                        && (bestChild < 0 || est.RmsResidualMetres < best.RmsResidualMetres))
                    {
                        bestChild = c;
                        bestParent = p;
                        best = est;
                        bestReference = reference;
                    }
                }
            }
            if (bestChild < 0)
            {
                return attached;
            }
            SphereJointEstimator.TryEstimate(take, frames, cals[bestParent], cals[bestChild], out best, out bestReference);
            attached[bestChild] = best;
            parent[bestChild] = bestParent;
            if (cals[bestChild].Markers.Length == 2)
            {
                PoseWithJoint(take, frames, cals[bestParent], cals[bestChild], best);
                posed[bestChild] = true;
            }
        }
    }

    /// <summary>Poses a two-marker segment in every sampled frame from its markers and its parent's joint.</summary>
    private static void PoseWithJoint(Take take, int[] frames, SegmentCalibration parent, SegmentCalibration child, JointCentreEstimate joint)
    {
        Vec3[] template = [child.Template[0], child.Template[1], joint.CentreInB];
        var measured = new Vec3[3];
        for (var s = 0; s < frames.Length; s++)
        {
            child.Poses[s] = RigidTransform.Missing;
            if (!parent.Poses[s].IsValid)
            {
                continue;
            }
            measured[0] = take.Get(frames[s], child.Markers[0]);
            measured[1] = take.Get(frames[s], child.Markers[1]);
            measured[2] = parent.Poses[s].Apply(joint.CentreInA);
            if (measured[0].IsValid && measured[1].IsValid && HornSolver.TrySolve(template, measured, [], out var fit))
            {
                child.Poses[s] = fit.Pose;
            }
        }
    }

    private static SegmentCalibration Copy(SegmentCalibration source, int frameCount)
    {
        var copy = new SegmentCalibration(source.Markers, frameCount)
        {
            ReferenceFrame = source.ReferenceFrame,
            ReferencePose = source.ReferencePose,
            Posable = source.Posable,
        };
        Array.Copy(source.Template, copy.Template, source.Template.Length);
        Array.Copy(source.Spread, copy.Spread, source.Spread.Length);
        return copy;
    }

    /// <summary>Up to <paramref name="maxFrames"/> frame indices evenly spread over the take.</summary>
    internal static int[] SampleFrames(int frameCount, int maxFrames)
    {
        var n = Math.Min(frameCount, maxFrames);
        var frames = new int[n];
        for (var i = 0; i < n; i++)
        {
            frames[i] = n == frameCount ? i : (int)((long)i * frameCount / n);
        }
        return frames;
    }

    private static (List<int[]> Groups, List<string?> Names) ResolveGroups(Take take, IReadOnlyList<MarkerGroup> given)
    {
        var groups = new List<int[]>();
        var names = new List<string?>();
        var used = new HashSet<int>();
        for (var g = 0; g < given.Count; g++)
        {
            var members = new List<int>();
            for (var m = 0; m < given[g].Markers.Count; m++)
            {
                var name = given[g].Markers[m];
                var index = take.IndexOf(name);
                if (index < 0)
                {
                    throw new ArgumentException(string.Create(CultureInfo.InvariantCulture,
                        $"options.Groups[{g}] ('{given[g].Name}').Markers[{m}]: the take has no marker '{name}'"), nameof(given));
                }
                if (!used.Add(index))
                {
                    throw new ArgumentException(string.Create(CultureInfo.InvariantCulture,
                        $"options.Groups[{g}] ('{given[g].Name}').Markers[{m}]: marker '{name}' is in more than one group"), nameof(given));
                }
                members.Add(index);
            }
            groups.Add([.. members]);
            names.Add(given[g].Name);
        }
        return (groups, names);
    }

    /// <summary>A segment's name: the given one, else its markers' common label prefix (after any
    /// "Subject:" part, without trailing digits or separators), else Segment{n}.</summary>
    internal static List<string> NameSegments(Take take, List<int[]> groups, List<string?> given)
    {
        var names = new List<string>(groups.Count);
        var taken = new HashSet<string>(StringComparer.Ordinal);
        for (var g = 0; g < groups.Count; g++)
        {
            if (given[g] is { } fixedName)
            {
                names.Add(fixedName);
                taken.Add(fixedName);
                continue;
            }
            // Markers of one asset ("ForearmL:Marker1", "ForearmL:Marker2") are named after it; otherwise after
            // the common prefix of their labels (without any "Subject:" part and trailing digits).
            string? asset = null;
            var sameAsset = true;
            string? prefix = null;
            foreach (var m in groups[g])
            {
                var label = take.MarkerNames[m];
                var colon = label.LastIndexOf(':');
                var owner = colon > 0 ? label[..colon] : string.Empty;
                if (asset is null)
                {
                    asset = owner;
                }
                else if (!string.Equals(asset, owner, StringComparison.Ordinal))
                {
                    sameAsset = false;
                }
                if (colon >= 0)
                {
                    label = label[(colon + 1)..];
                }
                prefix = prefix is null ? label : CommonPrefix(prefix, label);
            }
            var ownerName = asset is { Length: > 0 } && sameAsset ? asset[(asset.LastIndexOf(':') + 1)..] : string.Empty;
            prefix = (prefix ?? string.Empty).TrimEnd('0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '_', '-', ' ', '.');
            if (ownerName.Length > 0 && !taken.Contains(ownerName) && !IsSubjectOnly(take, asset!))
            {
                prefix = ownerName;
            }
            else if (groups[g].Length == 1)
            {
                // A lone marker names its segment (the whole label after any "Subject:" part).
                var label = take.MarkerNames[groups[g][0]];
                prefix = label[(label.LastIndexOf(':') + 1)..];
                if (prefix.Length == 0 || taken.Contains(prefix))
                {
                    prefix = string.Create(CultureInfo.InvariantCulture, $"Segment{g + 1}");
                }
            }
            else if (prefix.Length < 2 || taken.Contains(prefix))
            {
                prefix = string.Create(CultureInfo.InvariantCulture, $"Segment{g + 1}");
            }
            names.Add(prefix);
            taken.Add(prefix);
        }
        return names;
    }

    /// <summary>True when <paramref name="asset"/> prefixes every marker of the take (a subject name such as
    /// "Derrick:", not an asset of this group).</summary>
    private static bool IsSubjectOnly(Take take, string asset)
    {
        var prefix = asset + ":";
        foreach (var name in take.MarkerNames)
        {
            if (!name.StartsWith(prefix, StringComparison.Ordinal))
            {
                return false;
            }
        }
        return true;
    }

    private static string CommonPrefix(string a, string b)
    {
        var n = 0;
        while (n < a.Length && n < b.Length && a[n] == b[n])
        {
            n++;
        }
        return a[..n];
    }
}
