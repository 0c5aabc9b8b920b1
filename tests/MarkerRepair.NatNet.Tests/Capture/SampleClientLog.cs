using System.Globalization;
using System.Numerics;
using System.Text.RegularExpressions;

namespace MarkerRepair.NatNet.Tests.Capture;

/// <summary>
/// Parses what the vendor's SampleClient printed (values rounded to 2 decimals). Lines from other
/// threads interleave with a frame's lines; they simply do not match the patterns.
/// </summary>
internal sealed partial class SampleClientLog
{
    public sealed class Frame
    {
        public int FrameId { get; init; }
        public double Timestamp { get; set; }
        public double SoftwareLatencyMs { get; set; }
        public double SystemLatencyMs { get; set; }
        public string Timecode { get; set; } = "";
        public int OtherMarkerCount { get; set; } = -1;
        public List<Vector3> OtherMarkers { get; } = [];
        public int RigidBodyCount { get; set; } = -1;
        public List<(int Id, float Error, bool Valid, float[] Pose)> RigidBodies { get; } = [];
        public int LabeledMarkerCount { get; set; } = -1;
        public List<(int Model, int Marker, bool Occluded, bool PcSolved, bool ModelSolved, float Size, Vector3 Position)> LabeledMarkers { get; } = [];
    }

    public List<Frame> Frames { get; } = [];
    public string? Application { get; private set; }
    public string? NatNetVersion { get; private set; }
    public double? FrameRate { get; private set; }
    public int? AnalogSamplesPerMocapFrame { get; private set; }

    private static float P(string s) => float.Parse(s, NumberStyles.Float, CultureInfo.InvariantCulture);

    public static SampleClientLog Parse(string path)
    {
        var log = new SampleClientLog();
        Frame? f = null;
        var expectPose = false;
        foreach (var line in File.ReadLines(path))
        {
            Match m;
            if (expectPose && (m = PoseLine().Match(line)).Success)
            {
                var pose = m.Groups[1].Value.Split('\t', StringSplitOptions.RemoveEmptyEntries).Select(P).ToArray();
                var last = f!.RigidBodies[^1];
                f.RigidBodies[^1] = (last.Id, last.Error, last.Valid, pose);
                expectPose = false;
                continue;
            }
            if ((m = FrameIdLine().Match(line)).Success)
            {
                f = new Frame { FrameId = int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture) };
                log.Frames.Add(f);
            }
            else if ((m = AppLine().Match(line)).Success)
            {
                log.Application = m.Groups[1].Value;
            }
            else if ((m = NatNetLine().Match(line)).Success)
            {
                log.NatNetVersion = m.Groups[1].Value;
            }
            else if ((m = RateLine().Match(line)).Success)
            {
                log.FrameRate = P(m.Groups[1].Value);
            }
            else if ((m = AnalogLine().Match(line)).Success)
            {
                log.AnalogSamplesPerMocapFrame = int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture);
            }
            else if (f is null)
            {
                continue;
            }
            else if ((m = TimestampLine().Match(line)).Success)
            {
                f.Timestamp = P(m.Groups[1].Value);
            }
            else if ((m = SoftwareLine().Match(line)).Success)
            {
                f.SoftwareLatencyMs = P(m.Groups[1].Value);
            }
            else if ((m = SystemLine().Match(line)).Success)
            {
                f.SystemLatencyMs = P(m.Groups[1].Value);
            }
            else if ((m = TimecodeLine().Match(line)).Success)
            {
                f.Timecode = m.Groups[1].Value;
            }
            else if ((m = OtherCountLine().Match(line)).Success)
            {
                f.OtherMarkerCount = int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture);
            }
            else if ((m = OtherLine().Match(line)).Success)
            {
                f.OtherMarkers.Add(new Vector3(P(m.Groups[2].Value), P(m.Groups[3].Value), P(m.Groups[4].Value)));
            }
            else if ((m = RigidCountLine().Match(line)).Success)
            {
                f.RigidBodyCount = int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture);
            }
            else if ((m = RigidLine().Match(line)).Success)
            {
                f.RigidBodies.Add((int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture), P(m.Groups[2].Value), m.Groups[3].Value == "1", []));
                expectPose = true;
            }
            else if ((m = LabeledCountLine().Match(line)).Success)
            {
                f.LabeledMarkerCount = int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture);
            }
            else if ((m = LabeledLine().Match(line)).Success)
            {
                f.LabeledMarkers.Add((
                    int.Parse(m.Groups[1].Value, CultureInfo.InvariantCulture),
                    int.Parse(m.Groups[2].Value, CultureInfo.InvariantCulture),
                    m.Groups[3].Value == "1", m.Groups[4].Value == "1", m.Groups[5].Value == "1",
                    P(m.Groups[6].Value),
                    new Vector3(P(m.Groups[7].Value), P(m.Groups[8].Value), P(m.Groups[9].Value))));
            }
        }
        return log;
    }

    [GeneratedRegex(@"^FrameID : (\d+)$")]
    private static partial Regex FrameIdLine();

    [GeneratedRegex(@"^Application: (.+)$")]
    private static partial Regex AppLine();

    [GeneratedRegex(@"^NatNet Version: ([\d.]+)$")]
    private static partial Regex NatNetLine();

    [GeneratedRegex(@"^Mocap Framerate : ([\d.]+)$")]
    private static partial Regex RateLine();

    [GeneratedRegex(@"^Analog Samples Per Mocap Frame : (\d+)$")]
    private static partial Regex AnalogLine();

    [GeneratedRegex(@"^Timestamp : ([-\d.]+)$")]
    private static partial Regex TimestampLine();

    [GeneratedRegex(@"^Software latency : ([-\d.]+) milliseconds$")]
    private static partial Regex SoftwareLine();

    [GeneratedRegex(@"^System latency : ([-\d.]+) milliseconds$")]
    private static partial Regex SystemLine();

    [GeneratedRegex(@"^Timecode : (.+)$")]
    private static partial Regex TimecodeLine();

    [GeneratedRegex(@"^Other Markers \[Count=(\d+)\]$")]
    private static partial Regex OtherCountLine();

    [GeneratedRegex(@"^Other Marker (\d+) : ([-\d.]+)\t([-\d.]+)\t([-\d.]+)$")]
    private static partial Regex OtherLine();

    [GeneratedRegex(@"^Rigid Bodies \[Count=(\d+)\]$")]
    private static partial Regex RigidCountLine();

    [GeneratedRegex(@"^Rigid Body \[ID=(\d+)\s+Error=([-\d.]+)\s+Valid=(\d)\]$")]
    private static partial Regex RigidLine();

    [GeneratedRegex(@"^\t([-\d.]+(?:\t[-\d.]+){6})$")]
    private static partial Regex PoseLine();

    [GeneratedRegex(@"^Labeled Markers \[Count=(\d+)\]$")]
    private static partial Regex LabeledCountLine();

    [GeneratedRegex(@"^Labeled Marker \[ModelID=(\d+), MarkerID=(\d+), Occluded=(\d), PCSolved=(\d), ModelSolved=(\d)\] \[size=([-\d.]+)\] \[pos=([-\d.]+),([-\d.]+),([-\d.]+)\]$")]
    private static partial Regex LabeledLine();
}
