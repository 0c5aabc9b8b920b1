using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Tests.Rigid;

/// <summary>
/// <see cref="PairChirality"/>: the side a pair of markers sits on among two partners rigid with both. Learned from a
/// moving rigid group it tells the labels from their exchange; from a group at rest, or with a partner that is not
/// rigid, it says nothing; its update allocates nothing.
/// </summary>
public sealed class PairChiralityTests
{
    private const double Rate = 100;
    private const int A = 0;
    private const int B = 1;

    /// <summary>Markers 0 and 1 mirror images across the plane of the partners 2 and 3 and the origin, on a body that
    /// turns at about 8 rad/s (0.4 m/s at the pair) and drifts (or stays at rest); marker 2 optionally slides 40 mm on the body at 1.5 Hz.
    /// Metres, 0.3 mm noise.</summary>
    private static Vec3[][] Scene(int frames, bool moving, bool slidingPartner, int seed)
    {
        Vec3[] offsets = [new(0.05, 0, 0), new(-0.05, 0, 0), new(0, 0.08, 0.01), new(0, 0.01, 0.08)];
        var rng = new Random(seed);
        var scene = new Vec3[frames][];
        for (var f = 0; f < frames; f++)
        {
            var t = f / Rate;
            var angle = moving ? 8.0 * t : 0;
            var rotation = (Quat.FromAxisAngle(new Vec3(0, 1, 0), angle) * Quat.FromAxisAngle(new Vec3(1, 0, 0), moving ? 0.5 * Math.Sin(1.3 * t) : 0)).Normalized();
            var pose = new RigidTransform(rotation, new Vec3(moving ? 0.3 * Math.Sin(0.7 * t) : 0, 1.0, 0));
            scene[f] = new Vec3[offsets.Length];
            for (var m = 0; m < offsets.Length; m++)
            {
                var offset = slidingPartner && m == 2 ? offsets[m] + new Vec3(0, 0.04 * Math.Sin(2 * Math.PI * 1.5 * t), 0) : offsets[m];
                scene[f][m] = pose.Apply(offset) + RandomGeometry.Gaussian(rng, 0.0003);
            }
        }
        return scene;
    }

    private static (PairChirality Chirality, PairDistanceStats Pairs) Learn(Vec3[][] scene)
    {
        var pairs = new PairDistanceStats(4, Rate, 2.0, 30);
        var chirality = new PairChirality(4, pairs, Rate);
        var clean = new[] { true, true, true, true };
        for (var f = 0; f < scene.Length; f++)
        {
            pairs.Update(scene[f], clean);
            chirality.Update(scene[f], clean, f > 0 ? scene[f - 1] : default);
        }
        return (chirality, pairs);
    }

    private static readonly MeasurementStatus[] AllMeasured = Enumerable.Repeat(MeasurementStatus.Accepted, 4).ToArray();

    private static readonly bool[] NoDoubt = new bool[4];

    [Fact]
    public void MovingRigidGroup_TellsTheLabelsFromTheirExchange()
    {
        var scene = Scene(400, moving: true, slidingPartner: false, 3);
        var (chirality, pairs) = Learn(scene);
        // The premise: the distances cannot tell (both markers 50 mm from the partners' plane, mirror images).
        Assert.True(Math.Abs(pairs.Mean(A, 2) - pairs.Mean(B, 2)) < 0.001);
        Assert.True(Math.Abs(pairs.Mean(A, 3) - pairs.Mean(B, 3)) < 0.001);
        var raw = (Vec3[])scene[^1].Clone();
        Assert.Equal(-1, chirality.Judge(A, B, raw, AllMeasured, NoDoubt));
        Assert.Equal(-1, chirality.Judge(B, A, raw, AllMeasured, NoDoubt));
        (raw[A], raw[B]) = (raw[B], raw[A]);
        Assert.Equal(1, chirality.Judge(A, B, raw, AllMeasured, NoDoubt));
        var missing = (MeasurementStatus[])AllMeasured.Clone();
        missing[3] = MeasurementStatus.Missing;
        Assert.Equal(0, chirality.Judge(A, B, raw, missing, NoDoubt));
    }

    [Fact]
    public void GroupAtRest_OrWithAPartnerThatSlides_GivesNoVerdict()
    {
        var still = Scene(400, moving: false, slidingPartner: false, 4);
        var (atRest, _) = Learn(still);
        Assert.Equal(0, atRest.Samples(A, B));
        Assert.Equal(0, atRest.Judge(A, B, still[^1], AllMeasured, NoDoubt));

        // Partner 2 slides 40 mm on the body: its distances spread over 15 mm, so only one rigid partner is left.
        var sliding = Scene(400, moving: true, slidingPartner: true, 5);
        var (loose, _) = Learn(sliding);
        var raw = (Vec3[])sliding[^1].Clone();
        (raw[A], raw[B]) = (raw[B], raw[A]);
        Assert.Equal(0, loose.Judge(A, B, raw, AllMeasured, NoDoubt));
    }

    [Fact]
    public void Update_AllocatesNothing()
    {
        var scene = Scene(300, moving: true, slidingPartner: false, 6);
        var pairs = new PairDistanceStats(4, Rate, 2.0, 30);
        var chirality = new PairChirality(4, pairs, Rate);
        var clean = new[] { true, true, true, true };
        long Run(int from, int to)
        {
            var before = GC.GetAllocatedBytesForCurrentThread();
            for (var f = from; f < to; f++)
            {
                pairs.Update(scene[f], clean);
                chirality.Update(scene[f], clean, scene[f - 1]);
                chirality.Judge(A, B, scene[f], AllMeasured, NoDoubt);
            }
            return GC.GetAllocatedBytesForCurrentThread() - before;
        }
        Run(1, 150);
        Assert.Equal(0, Math.Min(Run(150, 200), Math.Min(Run(200, 250), Run(250, 300))));
    }
}
