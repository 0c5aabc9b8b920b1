using MarkerRepair.Core.Filtering;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Takes;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Tests.Pipeline;

namespace MarkerRepair.Core.Tests.Filtering;

public sealed class KalmanNoiseEstimatorTests
{
    [Theory]
    [InlineData(50.0, 0.0005)]
    [InlineData(120.0, 0.0005)]
    [InlineData(120.0, 0.0002)]
    public void Estimate_RecoversTheMeasurementNoise(double rate, double noiseSd)
    {
        var truth = SyntheticMotion.Truth(12, (int)(rate * 30), rate, 5);
        var noisy = SyntheticMotion.WithNoise(truth, noiseSd, 6);
        var e = KalmanNoiseEstimator.Estimate(noisy);
        Assert.InRange(e.MeasurementSdMm, noiseSd * 1e3 * 0.9, noiseSd * 1e3 * 1.15);
    }

    [Fact]
    public void Estimate_RecoversTheRmsAccelerationOfASinusoid()
    {
        // x = A sin(w t) on one axis: r.m.s. acceleration A w^2 / sqrt(2), spread over three axes.
        const double rate = 120;
        const double amplitude = 0.2;
        var w = 2 * Math.PI * 1.5;
        var take = new Take(rate, 0, ["a"], 3600);
        for (var f = 0; f < take.FrameCount; f++)
        {
            take.Set(f, 0, new Vec3(amplitude * Math.Sin(w * f / rate), 1, 2));
        }
        var noisy = SyntheticMotion.WithNoise(take, 0.0001, 2);
        var e = KalmanNoiseEstimator.Estimate(noisy);
        var expected = amplitude * w * w / Math.Sqrt(2) / Math.Sqrt(3) * 1e3;
        Assert.InRange(e.AccelerationSdMmPerS2, expected * 0.9, expected * 1.1);
        Assert.InRange(e.MeasurementSdMm, 0.08, 0.13);
    }

    [Fact]
    public void Estimate_DefaultsAreOfTheMeasuredOrder()
    {
        // What RepairOptions' defaults rest on, measured on the synthetic limb motion at 120 Hz with 0.5 mm
        // noise: R sd about 0.5 mm, r.m.s. acceleration a few m/s^2 (the real tennis serve, 50 Hz: R sd
        // 0.08 mm, sigmaA 9.8 m/s^2, p99 30 m/s^2). The initial sigmaA (10 m/s^2) is of that order.
        var noisy = SyntheticMotion.WithNoise(SyntheticMotion.Truth(41, 120 * 30, 120, 9), 0.0005, 1);
        var e = KalmanNoiseEstimator.Estimate(noisy);
        var d = RepairOptions.Default;
        Assert.InRange(Math.Sqrt(d.MeasurementVarianceMm2), e.MeasurementSdMm * 0.8, e.MeasurementSdMm * 1.25);
        Assert.InRange(d.AccelerationSdMmPerS2, e.AccelerationSdMmPerS2, e.AccelerationP99MmPerS2);
    }

    [Fact]
    public void Estimate_TooFewSamples_Throws()
    {
        var take = new Take(100, 0, ["a"], 4);
        Assert.Throws<ArgumentException>(() => KalmanNoiseEstimator.Estimate(take));
    }
}
