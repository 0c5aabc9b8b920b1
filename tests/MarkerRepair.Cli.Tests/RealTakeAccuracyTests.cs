using System.Globalization;
using System.Text.Json;
using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Pipeline;
using MarkerRepair.Core.Takes;
using MarkerRepair.Takes;
using MarkerRepair.Tests;

namespace MarkerRepair.Cli.Tests;

/// <summary>
/// Accuracy through the command-line contract (<c>evaluate --json</c>), on the shared real tennis serve and on the
/// shipped synthetic take, realtime mode with the body model learned online: the properties the README's tables
/// claim, with margins, on a gap list other than the README's (so other trials) to keep them from being tuned to
/// one set of trials.
/// </summary>
public sealed class RealTakeAccuracyTests
{
    private static readonly Lazy<Dictionary<(string Scenario, int Gap, string Method), (double Rmse, double Unfilled)>> Tennis = new(() =>
        Evaluate(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"), "6,25,50"));

    private static readonly Lazy<Dictionary<(string Scenario, int Gap, string Method), (double Rmse, double Unfilled)>> Synthetic = new(() =>
        Evaluate(Path.Combine(SharedData.RepoRoot(), "samples", "takes", "walk-120hz.truth.c3d"), "30,240"));

    [Theory]
    [InlineData("single")]
    [InlineData("segment")]
    [InlineData("multi")]
    public void TennisServe_Realtime_BeatsHoldLastAndConstantVelocity_AtEveryGap(string scenario)
    {
        foreach (var gap in new[] { 6, 25, 50 })
        {
            var realtime = Tennis.Value[(scenario, gap, "realtime")];
            Assert.True(realtime.Rmse < Tennis.Value[(scenario, gap, "const-velocity")].Rmse, Describe(Tennis.Value, scenario, gap));
            Assert.True(realtime.Rmse < Tennis.Value[(scenario, gap, "hold-last")].Rmse, Describe(Tennis.Value, scenario, gap));
            Assert.True(realtime.Unfilled < 0.02, Describe(Tennis.Value, scenario, gap));
        }
    }

    [Fact]
    public void TennisServe_Realtime_SingleMarkersAndThirtyPercent_BeatLinearInterpolation_FromAQuarterSecond()
    {
        foreach (var scenario in new[] { "single", "multi" })
        {
            foreach (var gap in new[] { 25, 50 })
            {
                Assert.True(Tennis.Value[(scenario, gap, "realtime")].Rmse < Tennis.Value[(scenario, gap, "linear")].Rmse, Describe(Tennis.Value, scenario, gap));
            }
        }
        // The donor fills: a hidden skin marker of the serve is carried by the markers that move with it.
        Assert.True(Tennis.Value[("single", 50, "realtime")].Rmse < 80, Describe(Tennis.Value, "single", 50));
    }

    [Fact]
    public void TennisServe_Realtime_CorrectsSpikes_AndUndoesSwaps()
    {
        Assert.True(Tennis.Value[("spike", 0, "realtime")].Rmse < 0.4 * Tennis.Value[("spike", 0, "as-corrupted")].Rmse, Describe(Tennis.Value, "spike", 0));
        // On this gap list one swap starts inside the take's own glitches and is missed (21.6 mm against 210.5 mm
        // as corrupted); every other swap is undone for its whole length.
        Assert.True(Tennis.Value[("swap", 0, "realtime")].Rmse < 0.15 * Tennis.Value[("swap", 0, "as-corrupted")].Rmse, Describe(Tennis.Value, "swap", 0));
    }

    [Fact]
    public void TennisServe_RepairedAsRecorded_PassesTheRacketArmsSuddenAccelerations_WhereItsPartnersBackThem()
    {
        // Repaired as it is, the serve's own glitches (RELB, RUPA and RFRM at frames 190 to 199 at 5 to 10 m/s, LWRA at
        // 400) are replaced. Three sudden accelerations of the racket arm fail the filter's jump test but keep their
        // distances to the markers that move with them: RWRA at 200 and 745, RELB at 570. Without the geometry's verdict
        // they were replaced too (18 samples instead of 15). RFRM at 199 and RWRA at 200 (9 and 10 m/s, each just after
        // a run of its own accepted as motion) now pass the jump test: a track restarted on evidence of fast motion keeps
        // the accelerations it has shown (13 samples instead of 14).
        using var dir = new TempDir();
        var report = dir.File("report.json");
        var (exit, _, error) = CliRunner.Run("repair", SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"),
            "-o", dir.File("repaired.c3d"), "--report", report);
        Assert.True(exit == 0, error);
        using var doc = JsonDocument.Parse(File.ReadAllText(report));
        var root = doc.RootElement;
        var corrected = root.GetProperty("totals").GetProperty("corrected").GetInt32();
        Assert.True(corrected <= 13, $"{corrected} samples of the serve as recorded replaced");
        var acquitted = ReportEvents(root, "jump-acquitted");
        Assert.Contains(("Derrick:RELB", 570), acquitted);
        Assert.Contains(("Derrick:RWRA", 745), acquitted);
        var jumps = ReportEvents(root, "jump");
        Assert.DoesNotContain(("Derrick:RWRA", 200), jumps);
        Assert.DoesNotContain(("Derrick:RFRM", 199), jumps);
    }

    /// <summary>The (marker, frame) of every event of <paramref name="kind"/> in a `repair --report` document.</summary>
    private static List<(string? Marker, int Frame)> ReportEvents(JsonElement root, string kind) =>
        root.GetProperty("events").EnumerateArray()
            .Where(e => e.GetProperty("kind").GetString() == kind)
            .Select(e => (e.GetProperty("marker").GetString(), e.GetProperty("frame").GetInt32()))
            .ToList();

    [Fact]
    public void TennisServe_SpikeOnTheAcceleratingElbow_EndsWhereTheRigidPartnersPlaceTheMarkerBack()
    {
        // RELB displaced by 72 mm for 4 frames (366 to 369) while the arm accelerates from 1.3 to 3.5 m/s: the filter's
        // prediction coasts 140 mm and more off the elbow while the spike is held off, so the real marker back is
        // further from it than the spike was, and its distances to its partners cannot tell. The markers that moved
        // rigidly with it place it at the measurement: the spike ends at once (it was rejected for 7 more frames).
        var (truth, take, elbow, result) = RepairTennisSpike("Derrick:RELB", 366, 370, new Vec3(0.0195, 0.0466, 0.0518));
        for (var f = 366; f < 370; f++)
        {
            Assert.True((result.Output.Get(f, elbow) - truth.Get(f, elbow)).Length < 0.03, $"frame {f}: {(result.Output.Get(f, elbow) - truth.Get(f, elbow)).Length * 1000:F1} mm off");
        }
        for (var f = 370; f < 400; f++)
        {
            Assert.True(result.Output.Get(f, elbow) == truth.Get(f, elbow), $"frame {f}: {result.Output.Provenance![(f * take.MarkerCount) + elbow]}, {(result.Output.Get(f, elbow) - truth.Get(f, elbow)).Length * 1000:F1} mm off");
        }
        Assert.Contains(result.Events, e => e.Kind == RepairEventKind.JumpAcquitted && e.Marker == elbow && e.FrameNumber == truth.FrameNumber(370));
    }

    [Fact]
    public void TennisServe_SpikeOnTheSlowThigh_IsHeldOffWhileTheRigidPartnersPlaceTheMarkerElsewhere()
    {
        // RTHI displaced by 36 mm for 7 frames (409 to 415) at 0.1 m/s. The first frame is outside the gate; on the third
        // the coasting prediction's uncertainty has grown enough to let the spike in, and the partners' distances cannot
        // tell. The rigid placement can (chi-square 55 for the measurement, 6 for the prediction): the run goes on. (From
        // the fourth frame the placement, less sure at that age, no longer tells either, and the spike goes through.)
        var (truth, take, thigh, result) = RepairTennisSpike("Derrick:RTHI", 409, 416, new Vec3(0.0318, 0.0111, 0.0118));
        for (var f = 409; f < 412; f++)
        {
            var error = (result.Output.Get(f, thigh) - truth.Get(f, thigh)).Length;
            Assert.True(error < 0.01, $"frame {f}: {error * 1000:F1} mm off");
            Assert.Equal(SampleProvenance.Corrected, result.Output.Provenance![(f * take.MarkerCount) + thigh]);
        }
    }

    [Fact]
    public void TennisServe_ElbowAccelerationAfterItsNeighboursGap_IsLetInByTheRigidPlacement()
    {
        // RUPA hidden from frame 187 to 192 (6 frames). RELB at 199 (7.5 m/s, in the serve's fastest phase, after the
        // take's own glitches at 195 and 196) fails the jump test, and with RUPA just back its partners' distances cannot
        // tell: it was replaced, 18.7 mm off. The markers that moved rigidly with it place it at the measurement and the
        // prediction far off: it is let in, and every sample after it passes unchanged.
        var (truth, result) = RepairTennisWithHidden(["RUPA"], 187, 193);
        var elbow = truth.IndexOf("Derrick:RELB");
        AssertPassesUnchanged(truth, result, elbow, 197, 230);
        Assert.Contains(result.Events, e => e.Kind == RepairEventKind.JumpAcquitted && e.Marker == elbow && e.FrameNumber == truth.FrameNumber(199));
    }

    [Fact]
    public void TennisServe_WristBackOnItsTrackAtTenMetresPerSecond_KeepsItsAccelerationsThroughTheRestart()
    {
        // 12 markers hidden from frame 199 (the multi-marker scenario at seed 1), among them RWRA's partners RWRB and
        // RFIN. RWRA's own samples at 197 and 198 are the source's straight-line gap fill; 197 is rejected and the run is
        // accepted as motion at 198, restarting the filter. With its acceleration variance reset to the initial
        // 10 m/s^2, the wrist's next real measurement at 200 (10 m/s on an arc of 330 m/s^2) failed the jump test and
        // was replaced, 140 mm off, with no partner left to acquit it. It keeps the accelerations it has shown now.
        var (truth, result) = RepairTennisWithHidden(["C7", "CLAV", "LANK", "LHEE", "LTHI", "RFIN", "RSHO", "RTHI", "RUPA", "RWRB", "STRN", "T10"], 199, 299);
        AssertPassesUnchanged(truth, result, truth.IndexOf("Derrick:RWRA"), 198, 230);
    }

    [Fact]
    public void TennisServe_BackMarkerHiddenEarly_IsNotTakenByAFillThatDisagreesWithTheOthers()
    {
        // RBAK hidden for a second from frame 106, while the body model is still being learned (2 s into the take). The
        // skeleton's and the rigid fits' placements were hundreds of millimetres off while stating tens, and took the
        // fusion with them: 285 mm RMSE. The offers' consistency test, with the filter's extrapolation deciding between
        // two, takes the weight from the one that disagrees.
        var (truth, result) = RepairTennisWithHidden(["RBAK"], 106, 156);
        var rmse = GapRmse(truth, result, truth.IndexOf("Derrick:RBAK"), 106, 156);
        Assert.True(rmse < 0.075, $"{rmse * 1000:F1} mm RMSE over the gap");
    }

    [Fact]
    public void TennisServe_HandHiddenEarly_IsNotPlacedByAnArmTemplateItsOwnMarkersNoLongerFit()
    {
        // The racket hand (RFIN, RWRA, RWRB) hidden for half a second from frame 164, 3 s into the take. The online
        // model then holds the whole arm as one group; its fit keeps two of the four measured arm markers (the others
        // no longer fit the template in this pose) and placed the finger 540 mm off while stating 42 mm per axis:
        // 509 mm RMSE over the gap. The markers it left out now count against the fill's certainty.
        var (truth, result) = RepairTennisWithHidden(["RFIN", "RWRA", "RWRB"], 164, 189);
        var rmse = GapRmse(truth, result, truth.IndexOf("Derrick:RFIN"), 164, 189);
        Assert.True(rmse < 0.43, $"{rmse * 1000:F1} mm RMSE over the gap");
    }

    [Fact]
    public void TennisServe_ShoulderBackFromANineFrameSpike_IsLetInByThePlacementAlthoughThePredictionStrayedLittle()
    {
        // LSHO (0.6 m/s) displaced by 53 mm from frame 891 to 899, a spike of the evaluation's spike scenario at seed 3.
        // The filter coasts unfed while the spike is held off, and is 56 mm from the real marker when it comes back at
        // 900: outside the floor, and on none of the run's tests, so the real measurement was replaced for two more
        // frames (9.5 and 12.3 mm off). Its rigid partners place it at the measurement (chi-square 0.2) and the
        // prediction at 16.5: inside the gate, but with the measurement off the spike's track that is enough.
        var (truth, _, shoulder, result) = RepairTennisSpike("Derrick:LSHO", 891, 900, new Vec3(0.0498, -0.0163, 0.0075));
        for (var f = 891; f < 900; f++)
        {
            // The spike itself stays replaced.
            Assert.Equal(SampleProvenance.Corrected, result.Output.Provenance![(f * truth.MarkerCount) + shoulder]);
        }
        AssertPassesUnchanged(truth, result, shoulder, 900, 940);
        Assert.Contains(result.Events, e => e.Kind == RepairEventKind.JumpAcquitted && e.Marker == shoulder && e.FrameNumber == truth.FrameNumber(900));
    }

    [Fact]
    public void TennisServe_UpperArmBesideItsHiddenNeighbours_IsNotRejectedByAPartialFitThatStrays()
    {
        // 12 markers hidden from frame 134 to 158 (the multi-marker scenario at seed 2), among them RELB, RFRM and RSHO.
        // The fit of RUPA's segment to the markers left moved its template away from RUPA, which the filter followed at
        // 0.9 m/s: the stage called it a mis-track and replaced it for 9 frames, 3 to 89 mm off. A partial fit now judges
        // a measurement only when its template sides with the filter's prediction.
        var (truth, result) = RepairTennisWithHidden(["C7", "LANK", "LASI", "LHEE", "LWRA", "RANK", "RASI", "RBHD", "RELB", "RFRM", "RSHO", "T10"], 134, 159);
        AssertPassesUnchanged(truth, result, truth.IndexOf("Derrick:RUPA"), 134, 180);
    }

    [Fact]
    public void SyntheticWalk_HandHiddenUnderASegmentTheEarlyModelGotWrong_IsNotPlacedThroughIt()
    {
        // The right hand's three markers hidden for a second from frame 470 (the evaluation's segment scenario at seed
        // 6). Until frame 591 the online model holds the head with the right upper arm; that segment's fit fails while
        // the hand is hidden, and the skeleton placed the hand through it, swinging with the gait: up to 700 mm off while
        // stating 50 mm, 242 mm RMSE. A segment hung only from placed segments is offered no more.
        string[] hand = ["Skeleton:RWristOut", "Skeleton:RWristIn", "Skeleton:RHandOut"];
        var (truth, result) = RepairWithHidden(Path.Combine(SharedData.RepoRoot(), "samples", "takes", "walk-120hz.truth.c3d"), hand, 470, 590);
        foreach (var name in hand)
        {
            var rmse = GapRmse(truth, result, truth.IndexOf(name), 470, 590);
            Assert.True(rmse < 0.1, $"{name}: {rmse * 1000:F1} mm RMSE over the gap");
        }
    }

    [Fact]
    public void BasketballSprint_MarkerWithOneLooseDonor_IsFilledAsItsSteadiestDonorsAllow()
    {
        // SWL:Marker1 hidden for half a second from frame 2010 (a trial of the evaluation's single-marker scenario). Its
        // fill's stated uncertainty was the plain mean of its donors' distance variances, which the loosest donor
        // dominated, so the fusion weighed it as if it were that donor: 36.0 mm RMSE over the gap. The harmonic mean
        // follows the donors the fit leans on.
        var (truth, result) = RepairWithHidden(SharedData.File("takes/kineticstoolkit/kinematics_basket_sprint.c3d"), ["SWL:Marker1"], 2010, 2070);
        var rmse = GapRmse(truth, result, truth.IndexOf("SWL:Marker1"), 2010, 2070);
        Assert.True(rmse < 0.02, $"{rmse * 1000:F1} mm RMSE over the gap");
    }

    /// <summary>The tennis serve with the markers <paramref name="names"/> (without the subject's prefix) hidden from frame
    /// <paramref name="from"/> to before <paramref name="to"/>, repaired in realtime with the model learned online.</summary>
    private static (Take Truth, RepairResult Result) RepairTennisWithHidden(string[] names, int from, int to) =>
        RepairWithHidden(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"), [.. names.Select(n => "Derrick:" + n)], from, to);

    /// <summary>The take at <paramref name="path"/> with the markers <paramref name="names"/> hidden from frame
    /// <paramref name="from"/> to before <paramref name="to"/>, repaired in realtime with the model learned online.</summary>
    private static (Take Truth, RepairResult Result) RepairWithHidden(string path, string[] names, int from, int to)
    {
        var truth = TakeFiles.Read(path);
        var take = truth.Clone();
        foreach (var name in names)
        {
            var m = take.IndexOf(name);
            for (var f = from; f < to; f++)
            {
                take.Set(f, m, Vec3.Missing);
            }
        }
        return (truth, TakeRepairer.Repair(take, new RepairOptions(), null, RepairStages.ForTake(RepairMode.Realtime, null)));
    }

    /// <summary>Marker <paramref name="marker"/>'s RMSE against the truth from frame <paramref name="from"/> to before
    /// <paramref name="to"/>, metres.</summary>
    private static double GapRmse(Take truth, RepairResult result, int marker, int from, int to)
    {
        var se = 0.0;
        for (var f = from; f < to; f++)
        {
            se += (result.Output.Get(f, marker) - truth.Get(f, marker)).LengthSquared;
        }
        return Math.Sqrt(se / (to - from));
    }

    /// <summary>Marker <paramref name="marker"/>'s output equals the truth bit for bit from frame <paramref name="from"/>
    /// to before <paramref name="to"/>.</summary>
    private static void AssertPassesUnchanged(Take truth, RepairResult result, int marker, int from, int to)
    {
        for (var f = from; f < to; f++)
        {
            Assert.True(result.Output.Get(f, marker) == truth.Get(f, marker),
                $"frame {f}: {result.Output.Provenance![(f * truth.MarkerCount) + marker]}, {(result.Output.Get(f, marker) - truth.Get(f, marker)).Length * 1000:F1} mm off");
        }
    }

    /// <summary>The tennis serve with <paramref name="marker"/> displaced by <paramref name="offset"/> (metres) from frame
    /// <paramref name="from"/> to before <paramref name="to"/>, repaired in realtime with the model learned online.</summary>
    private static (Take Truth, Take Take, int Marker, RepairResult Result) RepairTennisSpike(string marker, int from, int to, Vec3 offset)
    {
        var truth = TakeFiles.Read(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"));
        var take = truth.Clone();
        var index = take.IndexOf(marker);
        for (var f = from; f < to; f++)
        {
            take.Set(f, index, truth.Get(f, index) + offset);
        }
        return (truth, take, index, TakeRepairer.Repair(take, new RepairOptions(), null, RepairStages.ForTake(RepairMode.Realtime, null)));
    }

    /// <summary>The tennis serve with markers <paramref name="first"/> and <paramref name="second"/> exchanged from frame
    /// <paramref name="from"/> to before <paramref name="to"/>, repaired in realtime with the model learned online.</summary>
    private static (Take Truth, Take Take, int First, int Second, RepairResult Result) RepairTennisWithSwap(string first, string second, int from, int to)
    {
        var truth = TakeFiles.Read(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"));
        var take = truth.Clone();
        var a = take.IndexOf(first);
        var b = take.IndexOf(second);
        for (var f = from; f < to; f++)
        {
            take.Set(f, a, truth.Get(f, b));
            take.Set(f, b, truth.Get(f, a));
        }
        return (truth, take, a, b, TakeRepairer.Repair(take, new RepairOptions(), null, RepairStages.ForTake(RepairMode.Realtime, null)));
    }

    [Fact]
    public void TennisServe_SwapThatEndedEarlyAtImpact_LabelsAreRightAgainWhenTheMarkersComeBack()
    {
        // RFIN and RWRA exchanged from frame 738 to 814. At the racket's impact (744, 12 m/s, where the take's own wrist
        // markers glitch) the swap is taken to have ended, and the exchanged labels pass for 71 frames: the donors'
        // 2 s of distances learn them. When the real labels come back at 815, that was taken for a new swap and kept to
        // the end of the take; the distances of the last 20 s back the real labels and veto it.
        var (truth, take, finger, wrist, result) = RepairTennisWithSwap("Derrick:RFIN", "Derrick:RWRA", 738, 815);
        foreach (var m in new[] { finger, wrist })
        {
            for (var f = 815; f < take.FrameCount; f++)
            {
                var error = (result.Output.Get(f, m) - truth.Get(f, m)).Length;
                Assert.True(error < 0.001 || !truth.Get(f, m).IsValid, $"{take.MarkerNames[m]} frame {f}: {error * 1000:F1} mm off");
            }
        }
    }

    [Fact]
    public void TennisServe_WristPairSwappedThroughImpact_StaysUndoneWhileTheHeldOffPredictionsCoastApart()
    {
        // RWRA and RWRB (100 mm apart either side of the forearm) exchanged from frame 721 to 781, through the racket's
        // impact at 10 to 13 m/s (a trial of the swap scenario at seed 4). At 744 the take's own RWRA glitch held both
        // off; their predictions coasted apart, so the two measurements, 100 mm apart as always, looked merged against
        // them, both were held off again until one was lost at 750, and the swap ended there: the exchanged labels
        // passed for 31 frames, 74 mm RMSE over the swap. A merge is now judged against the pair's own mean distance.
        var (truth, take, a, b, result) = RepairTennisWithSwap("Derrick:RWRA", "Derrick:RWRB", 721, 782);
        foreach (var m in new[] { a, b })
        {
            var rmse = GapRmse(truth, result, m, 721, 782);
            Assert.True(rmse < 0.01, $"{take.MarkerNames[m]}: {rmse * 1000:F1} mm RMSE over the swap");
        }
    }

    [Fact]
    public void TennisServe_Seed3_UndoesTheWristPairsSwaps_WhichOnlyTheirSideTells()
    {
        // With seed 3 two swaps exchange RWRA and RWRB, the wrist markers either side of the forearm: mirror images, so
        // no distance tells their labels apart. The first starts at 3 m/s inside both gates and is missed; the session
        // must not then "undo" it where it ends (that took the labels for 209 frames, 28.6 mm RMSE over the swaps):
        // the side the pair sits on between two markers rigid with it vetoes that exchange.
        var seed3 = Evaluate(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"), "6,12,25,50,100", seed: 3);
        Assert.True(seed3[("swap", 0, "realtime")].Rmse < 10, Describe(seed3, "swap", 0));
    }

    [Fact]
    public void SyntheticWalk_Realtime_BridgesTwoSecondGaps_SpikesAndSwaps()
    {
        var s = Synthetic.Value;
        Assert.True(s[("single", 240, "realtime")].Rmse < 15, Describe(s, "single", 240));
        Assert.True(s[("multi", 240, "realtime")].Rmse < 40, Describe(s, "multi", 240));
        Assert.True(s[("segment", 240, "realtime")].Rmse < 0.25 * s[("segment", 240, "linear")].Rmse, Describe(s, "segment", 240));
        foreach (var scenario in new[] { "single", "segment", "multi" })
        {
            foreach (var gap in new[] { 30, 240 })
            {
                Assert.True(s[(scenario, gap, "realtime")].Rmse < 0.5 * s[(scenario, gap, "linear")].Rmse, Describe(s, scenario, gap));
                Assert.Equal(0, s[(scenario, gap, "realtime")].Unfilled);
            }
        }
        Assert.True(s[("spike", 0, "realtime")].Rmse < 10, Describe(s, "spike", 0));
        Assert.True(s[("swap", 0, "realtime")].Rmse < 10, Describe(s, "swap", 0));
        Assert.Equal(0, s[("changed", -1, "realtime")].Rmse);
    }

    [Fact]
    public void TennisServe_Offline_IsAtMostHalfOfPchip_FromAQuarterSecond()
    {
        var offline = Evaluate(SharedData.File("takes/kineticstoolkit/kinematics_tennis_serve.c3d"), "14,30,60", mode: "offline",
            scenarios: "single,segment,multi");
        foreach (var scenario in new[] { "single", "segment", "multi" })
        {
            foreach (var gap in new[] { 14, 30, 60 })
            {
                // The closest cell, whole segments at 14 frames: 44.4 mm against PCHIP's 104.1 (69.1 before the offline
                // fusion's consistency test, 59.7 with it but before the smoother's uncertainty was scaled by its
                // innovations around the gap: the tossing arm's forearm at its peak, frame 740).
                Assert.True(offline[(scenario, gap, "offline")].Rmse <= 0.5 * offline[(scenario, gap, "pchip")].Rmse, Describe(offline, scenario, gap));
                Assert.Equal(0, offline[(scenario, gap, "offline")].Unfilled);
            }
        }
    }

    private static Dictionary<(string Scenario, int Gap, string Method), (double Rmse, double Unfilled)> Evaluate(string take, string gaps, int seed = 1,
        string mode = "realtime", string? scenarios = null)
    {
        string[] args = ["evaluate", take, "--gaps", gaps, "--mode", mode, "--json", "--seed", seed.ToString(CultureInfo.InvariantCulture)];
        if (scenarios is not null)
        {
            args = [.. args, "--scenario", scenarios];
        }
        var (exit, output, error) = CliRunner.Run(args);
        Assert.True(exit == 0, error);
        using var doc = JsonDocument.Parse(output);
        var rows = new Dictionary<(string, int, string), (double, double)>();
        foreach (var row in doc.RootElement.GetProperty("rows").EnumerateArray())
        {
            var key = (row.GetProperty("scenario").GetString()!, row.GetProperty("gapFrames").GetInt32(), row.GetProperty("method").GetString()!);
            rows[key] = (row.GetProperty("rmseMm").GetDouble(), row.GetProperty("unfilledFraction").GetDouble());
        }
        // The row key ("changed", -1, method) carries the clean samples the repair changed by more than 1 mm.
        rows[("changed", -1, mode)] = (doc.RootElement.GetProperty("changedCleanSamples").GetInt64(), 0);
        return rows;
    }

    private static string Describe(Dictionary<(string Scenario, int Gap, string Method), (double Rmse, double Unfilled)> rows, string scenario, int gap) =>
        string.Join("; ", rows.Where(r => r.Key.Scenario == scenario && r.Key.Gap == gap)
            .Select(r => string.Create(CultureInfo.InvariantCulture, $"{r.Key.Method} {r.Value.Rmse:F1} mm ({r.Value.Unfilled:P1} unfilled)")));
}
