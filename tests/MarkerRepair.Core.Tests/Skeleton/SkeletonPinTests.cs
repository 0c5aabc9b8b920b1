using System.Globalization;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Skeleton;

namespace MarkerRepair.Core.Tests.Skeleton;

/// <summary>
/// Which tracked neighbours pin a hidden segment's joint in <see cref="SkeletonSolver"/>: one whose fit observed
/// its rotation, or one whose rotation is not observed (two markers and the prior) only when the joint is within
/// 2 cm of its origin, since an unobserved twist would swing a farther joint anywhere on a sphere.
/// Two segments, an upper one (root, four markers) and a lower one hanging from it (hidden after 2 s).
/// </summary>
public sealed class SkeletonPinTests
{
    private const double Rate = 120;
    private const int ShowFrames = 240;
    private const int HideFrames = 60;

    private static readonly Vec3[] UpperTemplate = [new(0.05, 0, 0), new(-0.04, 0.04, 0), new(0, -0.03, 0.05), new(0.02, 0.03, -0.04)];
    private static readonly Vec3[] LowerTemplate = [new(0.04, 0.01, 0), new(-0.03, 0.03, 0.02), new(0.01, -0.04, -0.03), new(0.0, 0.02, 0.05)];
    private static readonly Vec3 JointInLower = new(0, 0.2, 0);
    private static readonly string[] Names = ["U1", "U2", "U3", "U4", "L1", "L2", "L3", "L4"];

    private static BodyModel Model(Vec3 jointInUpper)
    {
        var upper = new List<SegmentMarker>();
        var lower = new List<SegmentMarker>();
        for (var k = 0; k < 4; k++)
        {
            upper.Add(new SegmentMarker(Names[k], UpperTemplate[k], 0.0005));
            lower.Add(new SegmentMarker(Names[4 + k], LowerTemplate[k], 0.0005));
        }
        return new BodyModel(
            [new BodySegment("Upper", upper, RigidTransform.Identity), new BodySegment("Lower", lower, RigidTransform.Identity)],
            [new BodyJoint("Upper", "Lower", jointInUpper, JointInLower, 0.001)]);
    }

    /// <summary>The upper segment turning about two axes while it moves; the lower one bending at the joint.</summary>
    private static (RigidTransform Upper, RigidTransform Lower) Poses(int f, Vec3 jointInUpper)
    {
        var t = f / Rate;
        var upperRotation = (Quat.FromAxisAngle(new Vec3(0, 1, 0), 0.8 * Math.Sin(2 * Math.PI * 0.4 * t))
            * Quat.FromAxisAngle(new Vec3(1, 0, 0.3).Normalized(), 0.5 * Math.Sin(2 * Math.PI * 0.3 * t))).Normalized();
        var upper = new RigidTransform(upperRotation, new Vec3(0.1 * Math.Sin(2 * Math.PI * 0.2 * t), 1.2, 0.1 * Math.Cos(2 * Math.PI * 0.25 * t)));
        var bend = Quat.FromAxisAngle(new Vec3(1, 0, 0), 0.6 + (0.4 * Math.Sin(2 * Math.PI * 0.5 * t)));
        var lowerRotation = (upperRotation * bend).Normalized();
        var joint = upper.Apply(jointInUpper);
        return (upper, new RigidTransform(lowerRotation, joint - lowerRotation.Rotate(JointInLower)));
    }

    /// <summary>Runs the two solvers over the take; after <see cref="ShowFrames"/> the lower segment is hidden and the
    /// upper one keeps <paramref name="upperMeasured"/> markers. Returns per hidden frame whether the lower segment was
    /// placed, and the largest error of its placed joint centre, metres.</summary>
    private static (bool[] Placed, bool[] UpperTwist, double WorstJointError) Run(Vec3 jointInUpper, int upperMeasured)
    {
        var model = Model(jointInUpper);
        var rigid = new RigidBodySolver(model, Names);
        var skeleton = new SkeletonSolver(rigid);
        var lower = model.IndexOfSegment("Lower");
        var upper = model.IndexOfSegment("Upper");
        var placed = new bool[HideFrames];
        var twist = new bool[HideFrames];
        var worst = 0.0;
        var frame = new Vec3[Names.Length];
        for (var f = 0; f < ShowFrames + HideFrames; f++)
        {
            var (u, l) = Poses(f, jointInUpper);
            var hidden = f >= ShowFrames;
            for (var k = 0; k < 4; k++)
            {
                frame[k] = hidden && k >= upperMeasured ? Vec3.Missing : u.Apply(UpperTemplate[k]);
                frame[4 + k] = hidden ? Vec3.Missing : l.Apply(LowerTemplate[k]);
            }
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
            if (!hidden)
            {
                Assert.Equal(SegmentFitQuality.Full, rigid.Quality[lower]);
                continue;
            }
            Assert.NotEqual(SegmentFitQuality.None, rigid.Quality[upper]);
            Assert.Equal(SegmentFitQuality.None, rigid.Quality[lower]);
            var h = f - ShowFrames;
            placed[h] = skeleton.Placed[lower];
            twist[h] = rigid.TwistObserved[upper];
            if (placed[h])
            {
                var error = (skeleton.Poses[lower].Apply(JointInLower) - u.Apply(jointInUpper)).Length;
                worst = Math.Max(worst, error);
            }
        }
        return (placed, twist, worst);
    }

    [Fact]
    public void HiddenSegment_HangsFromANeighbourWhoseRotationIsObserved()
    {
        var (placed, twist, worst) = Run(new Vec3(0.3, 0, 0), upperMeasured: 3);
        for (var h = 0; h < HideFrames; h++)
        {
            Assert.True(twist[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: upper twist not observed"));
            Assert.True(placed[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: lower not placed"));
        }
        Assert.True(worst < 1e-3, string.Create(CultureInfo.InvariantCulture, $"joint off by {worst * 1000:F2} mm"));
    }

    [Fact]
    public void HiddenSegment_IsNotPinnedToAFarJointOfANeighbourWhoseTwistIsUnobserved()
    {
        // Two upper markers: their line fixes all but the twist about it; the joint is 30 cm from the origin.
        var (placed, twist, _) = Run(new Vec3(0.3, 0, 0), upperMeasured: 2);
        // The first hidden frame, the lower segment's last full pose (one frame old) still completes the upper fit.
        for (var h = 1; h < HideFrames; h++)
        {
            Assert.False(twist[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: upper twist observed"));
            Assert.False(placed[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: lower placed from an unobserved twist"));
        }
    }

    [Fact]
    public void HiddenSegment_IsPinnedToANearJointEvenWithoutTheNeighboursTwist()
    {
        // The joint 15 mm from the upper segment's origin: an unobserved twist moves it little.
        var (placed, twist, worst) = Run(new Vec3(0.015, 0, 0), upperMeasured: 2);
        for (var h = 1; h < HideFrames; h++)
        {
            Assert.False(twist[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: upper twist observed"));
            Assert.True(placed[h], string.Create(CultureInfo.InvariantCulture, $"hidden frame {h}: lower not placed"));
        }
        Assert.True(worst < 0.01, string.Create(CultureInfo.InvariantCulture, $"joint off by {worst * 1000:F2} mm"));
    }

    [Theory]
    [InlineData(0.3, false)]
    [InlineData(0.015, true)]
    public void TrialPlacement_OfATrackedSegment_PinsOnlyWhatARealGapWould(double jointDistance, bool placedExpected)
    {
        // The upper segment keeps two markers and the lower one all four: the upper fit's twist is observed through the
        // joint the lower one places, which a gap of the lower one would take away. Its trial placement as if hidden (the
        // error the skeleton's offers are floored by) must not hang it from that joint: with the joint 30 cm out it is
        // not placed, as a real gap does not place it (above); 15 mm out, it is, as in a real gap.
        var jointInUpper = new Vec3(jointDistance, 0, 0);
        var model = Model(jointInUpper);
        var rigid = new RigidBodySolver(model, Names);
        var skeleton = new SkeletonSolver(rigid);
        var lower = model.IndexOfSegment("Lower");
        var upper = model.IndexOfSegment("Upper");
        var frame = new Vec3[Names.Length];
        var observedThroughTheJoint = 0;
        for (var f = 0; f < ShowFrames + HideFrames; f++)
        {
            var (u, l) = Poses(f, jointInUpper);
            for (var k = 0; k < 4; k++)
            {
                frame[k] = f >= ShowFrames && k >= 2 ? Vec3.Missing : u.Apply(UpperTemplate[k]);
                frame[4 + k] = l.Apply(LowerTemplate[k]);
            }
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
            if (f < ShowFrames)
            {
                continue;
            }
            observedThroughTheJoint += rigid.TwistObserved[upper] ? 1 : 0;
            Assert.Equal(placedExpected, skeleton.TryPlaceTracked(lower, out _));
        }
        Assert.Equal(HideFrames, observedThroughTheJoint);
    }

    [Fact]
    public void TrialPlacement_IsPinnedByATwoMarkerNeighbour_WhoseOtherNeighbourCompletesItsFit()
    {
        // Upper (four markers) - Middle (two markers) - Lower (four markers). Middle's twist comes from Upper's joint,
        // which a gap of Lower leaves in place: Lower's trial placement hangs from Middle's joint, as a real gap would.
        var upper = new List<SegmentMarker>();
        var middle = new List<SegmentMarker>();
        var lower = new List<SegmentMarker>();
        for (var k = 0; k < 4; k++)
        {
            upper.Add(new SegmentMarker(Names[k], UpperTemplate[k], 0.0005));
            lower.Add(new SegmentMarker("M" + Names[4 + k], LowerTemplate[k], 0.0005));
        }
        middle.Add(new SegmentMarker("Mid1", new Vec3(0.03, 0.05, 0), 0.0005));
        middle.Add(new SegmentMarker("Mid2", new Vec3(-0.02, -0.06, 0.01), 0.0005));
        var upperToMiddle = new Vec3(0.3, 0, 0);
        var middleToLower = new Vec3(0, -0.2, 0);
        var model = new BodyModel(
            [new BodySegment("Upper", upper, RigidTransform.Identity), new BodySegment("Middle", middle, RigidTransform.Identity),
                new BodySegment("Lower", lower, RigidTransform.Identity)],
            [new BodyJoint("Upper", "Middle", upperToMiddle, JointInLower, 0.001), new BodyJoint("Middle", "Lower", middleToLower, JointInLower, 0.001)]);
        string[] names = ["U1", "U2", "U3", "U4", "Mid1", "Mid2", "ML1", "ML2", "ML3", "ML4"];
        var rigid = new RigidBodySolver(model, names);
        var skeleton = new SkeletonSolver(rigid);
        var middleIndex = model.IndexOfSegment("Middle");
        var lowerIndex = model.IndexOfSegment("Lower");
        var frame = new Vec3[names.Length];
        var placedTrials = 0;
        for (var f = 0; f < ShowFrames; f++)
        {
            var (u, m) = Poses(f, upperToMiddle);
            var bend = Quat.FromAxisAngle(new Vec3(0, 0, 1), 0.5 + (0.3 * Math.Sin(2 * Math.PI * 0.6 * f / Rate)));
            var lowerRotation = (m.Rotation * bend).Normalized();
            var l = new RigidTransform(lowerRotation, m.Apply(middleToLower) - lowerRotation.Rotate(JointInLower));
            for (var k = 0; k < 4; k++)
            {
                frame[k] = u.Apply(UpperTemplate[k]);
                frame[6 + k] = l.Apply(LowerTemplate[k]);
            }
            frame[4] = m.Apply(middle[0].LocalPositionMetres);
            frame[5] = m.Apply(middle[1].LocalPositionMetres);
            rigid.Solve(frame, [], [], []);
            skeleton.Solve([]);
            if (f < 24)
            {
                continue; // the relative rotations of a prior-horizon ago
            }
            Assert.Equal(SegmentFitQuality.Partial, rigid.Quality[middleIndex]);
            Assert.True(rigid.TwistObserved[middleIndex]);
            if (skeleton.TryPlaceTracked(lowerIndex, out var pose))
            {
                placedTrials++;
                Assert.True((pose.Apply(JointInLower) - m.Apply(middleToLower)).Length < 0.005, $"frame {f}: joint off by {(pose.Apply(JointInLower) - m.Apply(middleToLower)).Length * 1000:F1} mm");
            }
        }
        Assert.Equal(ShowFrames - 24, placedTrials);
    }
}
