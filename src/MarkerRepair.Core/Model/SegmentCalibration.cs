using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;

namespace MarkerRepair.Core.Model;

/// <summary>The calibrated marker model of one segment and its pose in each sampled frame. Metres.</summary>
internal sealed class SegmentCalibration
{
    public SegmentCalibration(int[] markers, int frameCount)
    {
        Markers = markers;
        Template = new Vec3[markers.Length];
        Array.Fill(Template, Vec3.Missing);
        Spread = new double[markers.Length];
        Array.Fill(Spread, double.NaN);
        Poses = new RigidTransform[frameCount];
        Array.Fill(Poses, RigidTransform.Missing);
        ReferencePose = RigidTransform.Missing;
    }

    /// <summary>Take marker indices of the segment.</summary>
    public int[] Markers { get; }

    /// <summary>Local position per marker; <see cref="Vec3.Missing"/> when it could not be calibrated.</summary>
    public Vec3[] Template { get; }

    /// <summary>RMS distance between each marker and its template prediction over the fitted frames.</summary>
    public double[] Spread { get; }

    /// <summary>Pose per sampled frame (index into the sampled frames), Missing where not fitted.</summary>
    public RigidTransform[] Poses { get; }

    /// <summary>True when the segment can be posed from its own markers (three or more calibrated, not collinear).</summary>
    public bool Posable { get; set; }

    /// <summary>The pose at the reference frame.</summary>
    public RigidTransform ReferencePose { get; set; }

    /// <summary>Take frame index of the reference frame, or -1.</summary>
    public int ReferenceFrame { get; set; } = -1;
}
