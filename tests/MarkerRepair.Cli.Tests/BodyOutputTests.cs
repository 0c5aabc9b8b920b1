using System.Text.Json;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Model;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;

namespace MarkerRepair.Cli.Tests;

/// <summary><c>repair</c>'s rigid-body and bone outputs on the shipped synthetic take (samples/takes/walk-120hz.c3d and its truth).</summary>
public sealed class BodyOutputTests
{
    private static readonly Lazy<(Take Take, Take Truth)> Sample = new(() =>
    {
        var dir = Path.Combine(MarkerRepair.Tests.SharedData.RepoRoot(), "samples", "takes");
        return (TakeFiles.Read(Path.Combine(dir, "walk-120hz.c3d")), TakeFiles.Read(Path.Combine(dir, "walk-120hz.truth.c3d")));
    });

    /// <summary>The sample repaired in realtime with a model calibrated on its truth (so the templates are known).</summary>
    private static readonly Lazy<(BodyModel Model, RepairResult Result)> WithModel = new(() =>
    {
        var (take, truth) = Sample.Value;
        var model = BodyModel.Calibrate(truth);
        return (model, TakeRepairer.Repair(take, RepairOptions.Default, null, RepairStages.ForTake(RepairMode.Realtime, model)));
    });

    private static RigidBodyTrack Single(Take take, string name, RigidBodyKind kind) => take.RigidBodies.Single(t => t.Name == name && t.Kind == kind);

    [Fact]
    public void Repair_WithAModel_RecordsEverySegment_TrackedOnMostFrames_AndThePosesReproduceTheMarkers()
    {
        var (take, truth) = Sample.Value;
        var (model, result) = WithModel.Value;
        Assert.Equal(model.Segments.Count, result.Segments.Count);
        Assert.Equal(2 * model.Segments.Count, result.Output.RigidBodies.Count);
        foreach (var segment in model.Segments)
        {
            var rigid = Single(result.Output, segment.Name, RigidBodyKind.RigidBody);
            var tracked = rigid.Positions.Count(p => p.IsValid);
            Assert.True(tracked > 0.9 * take.FrameCount, $"{segment.Name}: tracked on {tracked} of {take.FrameCount} frames");
            double sumMeasured = 0, sumTruth = 0;
            int nMeasured = 0, nTruth = 0, nearMeasured = 0;
            for (var f = 0; f < take.FrameCount; f++)
            {
                if (!rigid.Positions[f].IsValid)
                {
                    continue;
                }
                var pose = new RigidTransform(rigid.Rotations[f], rigid.Positions[f]);
                foreach (var marker in segment.Markers)
                {
                    var m = take.IndexOf(marker.Name);
                    var predicted = pose.Apply(marker.LocalPositionMetres);
                    sumTruth += (predicted - truth.Get(f, m)).LengthSquared;
                    nTruth++;
                    if (take.Get(f, m).IsValid)
                    {
                        var d2 = (predicted - take.Get(f, m)).LengthSquared;
                        sumMeasured += d2;
                        nMeasured++;
                        nearMeasured += d2 < 0.003 * 0.003 ? 1 : 0;
                    }
                }
            }
            var rmsMeasured = Math.Sqrt(sumMeasured / nMeasured) * 1000;
            var rmsTruth = Math.Sqrt(sumTruth / nTruth) * 1000;
            // The sample's measurements hold spikes and swaps, which the fit rejects: nearly all the others are within 3 mm.
            var near = (double)nearMeasured / nMeasured;
            Assert.True(near > 0.97, $"{segment.Name}: {near:P1} of the measured markers within 3 mm of the template on the pose (RMS {rmsMeasured:F2} mm)");
            Assert.True(rmsTruth < 2, $"{segment.Name}: template on the pose {rmsTruth:F2} mm RMS from the true markers");
            var meanError = rigid.MeanErrorMetres.Where(float.IsFinite).Average() * 1000;
            Assert.True(meanError < rmsTruth + 0.5, $"{segment.Name}: mean marker error {meanError:F2} mm, template RMS to the truth {rmsTruth:F2} mm");
        }
    }

    [Fact]
    public void MotiveCsv_WrittenAndReadBack_KeepsTheTracks()
    {
        var (_, result) = WithModel.Value;
        using var dir = new TempDir();
        var path = dir.File("repaired.csv");
        TakeFiles.Write(result.Output, path, LengthUnit.Millimetres);
        var back = TakeFiles.Read(path);
        var tracks = result.Output.RigidBodies;
        Assert.Equal(tracks.Count, back.RigidBodies.Count);
        for (var i = 0; i < tracks.Count; i++)
        {
            var a = tracks[i];
            var b = back.RigidBodies[i];
            Assert.Equal(a.Name, b.Name);
            Assert.Equal(a.Id, b.Id);
            Assert.Equal(a.Kind, b.Kind);
            Assert.Equal(a.Parent, b.Parent);
            Assert.Equal(a.HasMeanError, b.HasMeanError);
            Assert.Empty(b.Markers);
            for (var f = 0; f < back.FrameCount; f++)
            {
                Assert.Equal(a.Positions[f].IsValid, b.Positions[f].IsValid);
                Assert.Equal(a.Rotations[f].IsValid, b.Rotations[f].IsValid);
                if (a.Positions[f].IsValid)
                {
                    Assert.True((a.Positions[f] - b.Positions[f]).Length < 1e-8, $"{a.Name} frame {f}: position");
                    var qa = a.Rotations[f];
                    var qb = b.Rotations[f];
                    Assert.True(Math.Abs(qa.X - qb.X) + Math.Abs(qa.Y - qb.Y) + Math.Abs(qa.Z - qb.Z) + Math.Abs(qa.W - qb.W) < 2.1e-6, $"{a.Name} frame {f}: rotation");
                }
                if (a.HasMeanError)
                {
                    Assert.Equal(float.IsFinite(a.MeanErrorMetres[f]), float.IsFinite(b.MeanErrorMetres[f]));
                    if (float.IsFinite(a.MeanErrorMetres[f]))
                    {
                        Assert.Equal(a.MeanErrorMetres[f], b.MeanErrorMetres[f], 1e-8f);
                    }
                }
            }
        }
        // A bone's parent names a bone of the file; the roots have none.
        var bones = back.RigidBodies.Where(t => t.Kind == RigidBodyKind.Bone).ToList();
        Assert.Contains(bones, t => t.Parent is null);
        Assert.All(bones.Where(t => t.Parent is not null), t => Assert.Contains(bones, p => p.Name == t.Parent));
    }

    [Fact]
    public void RepairVerb_OnlineModel_WritesTheTracksToCsv_AndTheSegmentsToTheReport()
    {
        var (take, _) = Sample.Value;
        using var dir = new TempDir();
        var input = Path.Combine(MarkerRepair.Tests.SharedData.RepoRoot(), "samples", "takes", "walk-120hz.c3d");
        var output = dir.File("repaired.csv");
        var report = dir.File("report.json");
        var (exit, _, error) = CliRunner.Run("repair", input, "-o", output, "--report", report);
        Assert.True(exit == 0, error);
        var back = TakeFiles.Read(output);
        Assert.Equal(take.MarkerNames, back.MarkerNames);

        using var doc = JsonDocument.Parse(File.ReadAllText(report));
        var root = doc.RootElement;
        // The fields outside checks rely on are still there.
        foreach (var name in new[] { "version", "input", "output", "mode", "frames", "markerCount", "totals", "markers", "events" })
        {
            Assert.True(root.TryGetProperty(name, out _), $"report lacks '{name}'");
        }
        Assert.Equal(take.MarkerCount, root.GetProperty("markers").GetArrayLength());
        var bodies = root.GetProperty("bodies");
        // 30 s: models learned at 2, 4, 8 and 16 s.
        Assert.Equal(4, bodies.GetProperty("modelVersions").GetInt32());
        var segments = bodies.GetProperty("segments").EnumerateArray().ToList();
        Assert.True(segments.Count >= 10, $"{segments.Count} segments");
        Assert.Equal(2 * segments.Count, back.RigidBodies.Count);
        var wellTracked = 0;
        foreach (var s in segments)
        {
            var rigid = Single(back, s.GetProperty("rigidBody").GetString()!, RigidBodyKind.RigidBody);
            var bone = Single(back, s.GetProperty("bone").GetString()!, RigidBodyKind.Bone);
            Assert.Equal("MarkerRepair:" + s.GetProperty("name").GetString(), bone.Name);
            var tracked = s.GetProperty("framesTracked").GetInt32();
            var placed = s.GetProperty("framesPlaced").GetInt32();
            Assert.Equal(tracked, rigid.Positions.Count(p => p.IsValid));
            Assert.Equal(tracked + placed, bone.Positions.Count(p => p.IsValid));
            Assert.Equal(take.FrameCount, tracked + placed + s.GetProperty("framesMissing").GetInt32());
            Assert.True(s.GetProperty("markers").GetArrayLength() >= 1);
            if (tracked > 0)
            {
                var mean = s.GetProperty("meanErrorMm").GetDouble();
                var p95 = s.GetProperty("p95ErrorMm").GetDouble();
                Assert.InRange(mean, 0.01, 30);
                Assert.InRange(p95, mean, 60);
            }
            else
            {
                Assert.Equal(JsonValueKind.Null, s.GetProperty("meanErrorMm").ValueKind);
            }
            // No model before 2 s (240 frames): those frames are missing.
            Assert.DoesNotContain(rigid.Positions.Take(239), p => p.IsValid);
            wellTracked += tracked > 0.8 * take.FrameCount ? 1 : 0;
        }
        Assert.True(wellTracked >= 8, $"{wellTracked} segments tracked on more than 80% of the frames");
    }

    [Fact]
    public void RepairVerb_NoBodies_AddsNoTracks_AndC3dAndTrcOutputsIgnoreThem()
    {
        using var dir = new TempDir();
        var input = Path.Combine(MarkerRepair.Tests.SharedData.RepoRoot(), "samples", "takes", "walk-120hz.c3d");
        var (exit, _, error) = CliRunner.Run("repair", input, "-o", dir.File("plain.csv"), "--no-bodies", "--report", dir.File("plain.json"));
        Assert.True(exit == 0, error);
        Assert.Empty(TakeFiles.Read(dir.File("plain.csv")).RigidBodies);
        using (var doc = JsonDocument.Parse(File.ReadAllText(dir.File("plain.json"))))
        {
            Assert.Equal(0, doc.RootElement.GetProperty("bodies").GetProperty("segments").GetArrayLength());
        }

        // The bodies are recorded (default) but C3D and TRC cannot hold them: written without them, markers intact.
        var (_, result) = WithModel.Value;
        Assert.NotEmpty(result.Output.RigidBodies);
        foreach (var ext in new[] { ".c3d", ".trc" })
        {
            var path = dir.File("with-bodies" + ext);
            TakeFiles.Write(result.Output, path, LengthUnit.Millimetres);
            var back = TakeFiles.Read(path);
            Assert.Empty(back.RigidBodies);
            Assert.Equal(result.Output.MarkerNames, back.MarkerNames);
            Assert.Equal(result.Output.FrameCount, back.FrameCount);
            Assert.True((back.Get(100, 3) - result.Output.Get(100, 3)).Length < 1e-4, ext);
        }
    }
}
