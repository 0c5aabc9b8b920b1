using MarkerRepair.Core.Geometry;
using MarkerRepair.Core.Rigid;
using MarkerRepair.Core.Takes;

namespace MarkerRepair.Core.Pipeline;

/// <summary>
/// The two output tracks of one segment (by name) and what a <see cref="BodyTrackRecorder"/> needs to fill
/// them frame by frame: the last recorded orientation of each (for the sign continuity) and the bone origin.
/// </summary>
internal sealed class BodySegmentRecord
{
    private Quat _lastRigid = Quat.Missing;
    private Quat _lastBone = Quat.Missing;

    internal BodySegmentRecord(string segment, RigidBodyTrack rigid, RigidBodyTrack bone)
    {
        Segment = segment;
        Rigid = rigid;
        Bone = bone;
    }

    /// <summary>The segment's name in the model.</summary>
    public string Segment { get; }

    /// <summary>The rigid-body track (pose of the rigid fit, with its mean marker error).</summary>
    public RigidBodyTrack Rigid { get; }

    /// <summary>The bone track (skeleton pose, origin at the joint with the parent).</summary>
    public RigidBodyTrack Bone { get; }

    /// <summary>The bone's origin in the segment's frame (the joint centre with its parent; zero for a root), metres.</summary>
    public Vec3 BoneOriginLocal { get; set; }

    /// <summary>The segment's markers in the last model version that had it.</summary>
    public IReadOnlyList<string> Markers { get; set; } = [];

    /// <summary>Frames with a rigid-body pose.</summary>
    public int FramesTracked { get; private set; }

    /// <summary>Frames with a bone pose but no rigid-body pose, placed by the skeleton.</summary>
    public int FramesPlaced { get; private set; }

    /// <summary>Records the rigid fit of frame <paramref name="frame"/>.</summary>
    public void SetRigid(int frame, RigidTransform pose, double meanErrorMetres)
    {
        Rigid.Rotations[frame] = Continuous(pose.Rotation, ref _lastRigid);
        Rigid.Positions[frame] = pose.Translation;
        Rigid.MeanErrorMetres[frame] = (float)meanErrorMetres;
        FramesTracked++;
    }

    /// <summary>Makes the storage of both tracks' block that holds frame <paramref name="frame"/> (see
    /// <see cref="FrameSeries{T}.Prepare"/>; callable from another thread than the recorder's).</summary>
    public void Prepare(int frame)
    {
        Rigid.Positions.Prepare(frame);
        Rigid.Rotations.Prepare(frame);
        Rigid.MeanErrorMetres.Prepare(frame);
        Bone.Positions.Prepare(frame);
        Bone.Rotations.Prepare(frame);
    }

    /// <summary>Records the skeleton pose of frame <paramref name="frame"/> (the bone's origin moved to its joint).</summary>
    public void SetBone(int frame, RigidTransform pose, bool placed)
    {
        Bone.Rotations[frame] = Continuous(pose.Rotation, ref _lastBone);
        Bone.Positions[frame] = pose.Apply(BoneOriginLocal);
        if (placed)
        {
            FramesPlaced++;
        }
    }

    /// <summary>
    /// <paramref name="q"/> or its negation (the same rotation), whichever is nearer the last recorded one
    /// (<c>dot(q_t, q_prev) &gt;= 0</c>, as Motive exports), so the components are continuous over time.
    /// </summary>
    internal static Quat Continuous(Quat q, ref Quat last)
    {
        if (last.IsValid)
        {
            q = q.NearestTo(last);
        }
        last = q;
        return q;
    }
}
