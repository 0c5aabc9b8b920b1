using MarkerRepair.Core.Frames;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Tests.Pipeline;

/// <summary>Good measurements are not rejected after a stage-bridged gap or a confirmed run, and a rejected
/// measurement takes a trusted rigid estimate over the filter's extrapolation.</summary>
public sealed class FusionAndRejectionTests
{
    private const double Rate = 120;

    /// <summary>Marker 0 on a circle of 0.3 m radius at 1 rev/s (accelerating), marker 1 still.</summary>
    private static Take CircleTake(int frames)
    {
        var take = new Take(Rate, 0, ["a", "b"], frames);
        for (var f = 0; f < frames; f++)
        {
            var t = f / Rate;
            take.Set(f, 0, new Vec3(0.3 * Math.Cos(2 * Math.PI * t), 1.0, 0.3 * Math.Sin(2 * Math.PI * t)));
            take.Set(f, 1, new Vec3(-0.3, 1.2, 0.0));
        }
        return take;
    }

    private static void Load(MarkerFrame frame, Take take, int f)
    {
        frame.FrameNumber = take.FirstFrame + f;
        frame.TimestampSeconds = f / take.FrameRateHz;
        for (var m = 0; m < take.MarkerCount; m++)
        {
            var p = take.Get(f, m);
            if (p.IsValid)
            {
                frame.SetMeasured(m, p);
            }
            else
            {
                frame.SetMissing(m);
            }
        }
    }

    [Fact]
    public void Process_ReturnAfterGapBridgedByBiasedStage_MeasurementPassesThrough()
    {
        var truth = CircleTake(400);
        var input = truth.Clone();
        for (var f = 200; f < 260; f++)
        {
            input.Set(f, 0, Vec3.Missing);
        }
        // The stage fills the gap 40 mm off with a confident sd: the fed filter's prediction is as far off.
        var stage = new OfferingStage(truth, 0, new Vec3(0.04, 0, 0), 0.001, markFullFit: false, onlyWhenRejected: false);
        var session = new RepairSession(input.MarkerNames, Rate, RepairOptions.Default, [stage]);
        var frame = session.CreateFrame();
        var filled = 0;
        for (var f = 0; f < input.FrameCount; f++)
        {
            Load(frame, input, f);
            session.Process(frame);
            if (f >= 260)
            {
                Assert.Equal(SampleProvenance.Measured, frame.Provenance[0]);
                Assert.Equal(truth.Get(f, 0), frame.Positions[0]);
            }
            else if (f >= 200 && frame.Provenance[0] == SampleProvenance.RigidBody)
            {
                filled++;
            }
        }
        Assert.True(filled >= 50, $"{filled} of 60 gap frames from the stage");
    }

    [Theory]
    [InlineData(true)]
    [InlineData(false)]
    public void Process_SpikeWithRigidOffer_TrustedOfferWinsElseBlend(bool trusted)
    {
        var truth = CircleTake(400);
        var input = truth.Clone();
        for (var f = 200; f < 208; f++)
        {
            input.Set(f, 0, truth.Get(f, 0) + new Vec3(0, 0.08, 0));
        }
        // Exact but with a large sd: only the trust mark (a full, rigid fit) makes it beat the prediction.
        var stage = new OfferingStage(truth, 0, Vec3.Zero, 0.005, markFullFit: trusted, onlyWhenRejected: true);
        var session = new RepairSession(input.MarkerNames, Rate, RepairOptions.Default, [stage]);
        var frame = session.CreateFrame();
        var worst = 0.0;
        for (var f = 0; f < input.FrameCount; f++)
        {
            Load(frame, input, f);
            session.Process(frame);
            if (f is >= 200 and < 208)
            {
                Assert.Equal(trusted ? SampleProvenance.RigidBody : SampleProvenance.Corrected, frame.Provenance[0]);
                worst = Math.Max(worst, (frame.Positions[0] - truth.Get(f, 0)).Length);
            }
            else
            {
                Assert.Equal(SampleProvenance.Measured, frame.Provenance[0]);
                Assert.Equal(truth.Get(f, 0), frame.Positions[0]);
            }
        }
        if (trusted)
        {
            Assert.Equal(0.0, worst, 9);
        }
        else
        {
            // The blend leans on the filter's extrapolation of the circle, which misses by millimetres.
            Assert.InRange(worst, 1e-4, 0.02);
        }
    }

    [Fact]
    public void RejectMeasurement_ConfirmedMotion_Refused()
    {
        var context = new RepairContext(["a", "b"], RepairOptions.Default, Rate, 16)
        {
            Point = FrameStagePoint.RigidBody,
        };
        context.StatusArray[0] = MeasurementStatus.Accepted;
        context.StatusArray[1] = MeasurementStatus.Accepted;
        context.ConfirmedMotion[0] = true;
        Assert.False(context.RejectMeasurement(0));
        Assert.Equal(MeasurementStatus.Accepted, context.StatusArray[0]);
        Assert.True(context.RejectMeasurement(1));
        Assert.Equal(MeasurementStatus.Rejected, context.StatusArray[1]);
    }

    /// <summary>Offers truth plus a bias for one marker when it has no accepted measurement.</summary>
    private sealed class OfferingStage(Take truth, int marker, Vec3 bias, double sd, bool markFullFit, bool onlyWhenRejected) : IFrameStage
    {
        public FrameStagePoint Point => FrameStagePoint.RigidBody;

        public void Process(MarkerFrame frame, RepairContext context)
        {
            var st = context.Status[marker];
            if (st is MeasurementStatus.Accepted || (onlyWhenRejected && st != MeasurementStatus.Rejected))
            {
                return;
            }
            var f = (int)(context.FrameNumber - truth.FirstFrame);
            if (context.OfferEstimate(marker, truth.Get(f, marker) + bias, sd, SampleProvenance.RigidBody) && markFullFit)
            {
                context.MarkOfferFromFullFit(marker);
            }
        }

        public void Reset()
        {
        }
    }
}
