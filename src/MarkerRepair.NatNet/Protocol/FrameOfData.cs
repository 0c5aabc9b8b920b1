using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// NAT_FRAMEOFDATA (7): one mocap frame, as a reusable object for the hot path. Every section lives in
/// a <see cref="NatNetArray{T}"/> whose capacity only grows, so decoding into an existing instance and
/// encoding from it allocate nothing in steady state (marker-set names are reused while unchanged).
/// Nested data (marker-set positions, skeleton bones, asset parts, 2.x rigid-body markers, analog
/// channels) is stored flat with index ranges. Positions are in the stream's units (Motive default:
/// metres) and Motive axes (Y-up, right-handed); quaternions X, Y, Z, W. Not thread-safe: one instance
/// per receive or send loop.
/// </summary>
public sealed class FrameOfData : INatNetMessage
{
    /// <inheritdoc />
    public NatNetMessageId MessageId => NatNetMessageId.FrameOfData;

    /// <summary>Motive's frame number.</summary>
    public int FrameNumber { get; set; }

    /// <summary>Marker sets (name and range into <see cref="MarkerSetMarkers"/>).</summary>
    public NatNetArray<FrameMarkerSet> MarkerSets { get; } = new();

    /// <summary>Positions of all marker sets, grouped by set.</summary>
    public NatNetArray<Vector3> MarkerSetMarkers { get; } = new();

    /// <summary>Legacy "other" (unlabeled) marker positions.</summary>
    public NatNetArray<Vector3> OtherMarkers { get; } = new();

    /// <summary>Rigid bodies.</summary>
    public NatNetArray<RigidBodyData> RigidBodies { get; } = new();

    /// <summary>2.x only: markers carried inside rigid bodies and skeleton bones (ranges in <see cref="RigidBodyData"/>).</summary>
    public NatNetArray<RigidBodyMarker> RigidBodyMarkers { get; } = new();

    /// <summary>Skeletons (2.1+), with ranges into <see cref="SkeletonBones"/>.</summary>
    public NatNetArray<SkeletonData> Skeletons { get; } = new();

    /// <summary>Bones of all skeletons, grouped by skeleton.</summary>
    public NatNetArray<RigidBodyData> SkeletonBones { get; } = new();

    /// <summary>Assets (4.1+), with ranges into <see cref="AssetRigidBodies"/> and <see cref="AssetMarkers"/>.</summary>
    public NatNetArray<AssetData> Assets { get; } = new();

    /// <summary>Rigid bodies of all assets, grouped by asset.</summary>
    public NatNetArray<RigidBodyData> AssetRigidBodies { get; } = new();

    /// <summary>Markers of all assets, grouped by asset.</summary>
    public NatNetArray<LabeledMarker> AssetMarkers { get; } = new();

    /// <summary>Labeled markers (2.3+), ids <c>model &lt;&lt; 16 | marker</c>.</summary>
    public NatNetArray<LabeledMarker> LabeledMarkers { get; } = new();

    /// <summary>Force plates (2.9+).</summary>
    public AnalogSection ForcePlates { get; } = new();

    /// <summary>Devices (2.11+).</summary>
    public AnalogSection Devices { get; } = new();

    /// <summary>NatNet 2.x only: the float "latency" field before the timecode (Motive 1.x fills it with a time in seconds).</summary>
    public float Latency { get; set; }

    /// <summary>SMPTE timecode (packed hours, minutes, seconds, frames).</summary>
    public uint Timecode { get; set; }

    /// <summary>Timecode sub-frame.</summary>
    public uint TimecodeSubframe { get; set; }

    /// <summary>Frame timestamp in seconds (2.6+; float32 on the wire in 2.6, double from 2.7; absent before 2.6).</summary>
    public double Timestamp { get; set; }

    /// <summary>3.0+: camera mid-exposure time, server clock ticks (see <see cref="NatNetConnectionInfo.HighResClockFrequency"/>).</summary>
    public long CameraMidExposureTimestamp { get; set; }

    /// <summary>3.0+: time the camera data was received, server clock ticks.</summary>
    public long CameraDataReceivedTimestamp { get; set; }

    /// <summary>3.0+: time the frame was transmitted, server clock ticks.</summary>
    public long TransmitTimestamp { get; set; }

    /// <summary>4.1+: precision (PTP) timestamp, whole seconds.</summary>
    public uint PrecisionTimestampSeconds { get; set; }

    /// <summary>4.1+: precision timestamp, fractional seconds (units of 2^-32 s).</summary>
    public uint PrecisionTimestampFractionalSeconds { get; set; }

    /// <summary>Frame params (2.6+): recording, tracked models changed.</summary>
    public FrameParams Params { get; set; }

    /// <summary>The end-of-data tag, normally 0; kept so a relayed frame is re-encoded bit for bit.</summary>
    public int EndOfDataTag { get; set; }

    /// <summary>Empties every section and zeroes the scalars; storage is kept.</summary>
    public void Clear()
    {
        FrameNumber = 0;
        MarkerSets.Clear();
        MarkerSetMarkers.Clear();
        OtherMarkers.Clear();
        RigidBodies.Clear();
        RigidBodyMarkers.Clear();
        Skeletons.Clear();
        SkeletonBones.Clear();
        Assets.Clear();
        AssetRigidBodies.Clear();
        AssetMarkers.Clear();
        LabeledMarkers.Clear();
        ForcePlates.Clear();
        Devices.Clear();
        Latency = 0;
        Timecode = 0;
        TimecodeSubframe = 0;
        Timestamp = 0;
        CameraMidExposureTimestamp = 0;
        CameraDataReceivedTimestamp = 0;
        TransmitTimestamp = 0;
        PrecisionTimestampSeconds = 0;
        PrecisionTimestampFractionalSeconds = 0;
        Params = FrameParams.None;
        EndOfDataTag = 0;
    }

    /// <summary>Appends a marker set with its positions.</summary>
    public void AddMarkerSet(string name, ReadOnlySpan<Vector3> positions)
    {
        ArgumentNullException.ThrowIfNull(name);
        MarkerSets.Add(new FrameMarkerSet(name, MarkerSetMarkers.Count, positions.Length));
        MarkerSetMarkers.AddRange(positions);
    }

    /// <summary>The positions of marker set <paramref name="setIndex"/>.</summary>
    public Span<Vector3> GetMarkerSetMarkers(int setIndex)
    {
        var s = MarkerSets[setIndex];
        return MarkerSetMarkers.AsSpan(s.FirstMarker, s.MarkerCount);
    }

    /// <summary>Appends a rigid body; for 2.x streams, <paramref name="legacyMarkers"/> are carried inside it (its range fields are set here).</summary>
    public void AddRigidBody(in RigidBodyData body, ReadOnlySpan<RigidBodyMarker> legacyMarkers = default)
    {
        RigidBodies.Add(body with { FirstLegacyMarker = RigidBodyMarkers.Count, LegacyMarkerCount = legacyMarkers.Length });
        RigidBodyMarkers.AddRange(legacyMarkers);
    }

    /// <summary>The 2.x markers carried inside a rigid body or bone.</summary>
    public Span<RigidBodyMarker> GetLegacyMarkers(in RigidBodyData body) =>
        RigidBodyMarkers.AsSpan(body.FirstLegacyMarker, body.LegacyMarkerCount);

    /// <summary>Appends a skeleton with its bones (their legacy marker ranges must already be valid or empty).</summary>
    public void AddSkeleton(int id, ReadOnlySpan<RigidBodyData> bones)
    {
        Skeletons.Add(new SkeletonData(id, SkeletonBones.Count, bones.Length));
        SkeletonBones.AddRange(bones);
    }

    /// <summary>The bones of skeleton <paramref name="skeletonIndex"/>.</summary>
    public Span<RigidBodyData> GetSkeletonBones(int skeletonIndex)
    {
        var s = Skeletons[skeletonIndex];
        return SkeletonBones.AsSpan(s.FirstBone, s.BoneCount);
    }

    /// <summary>Appends a 4.1+ asset with its rigid bodies and markers.</summary>
    public void AddAsset(int id, ReadOnlySpan<RigidBodyData> rigidBodies, ReadOnlySpan<LabeledMarker> markers)
    {
        Assets.Add(new AssetData(id, AssetRigidBodies.Count, rigidBodies.Length, AssetMarkers.Count, markers.Length));
        AssetRigidBodies.AddRange(rigidBodies);
        AssetMarkers.AddRange(markers);
    }

    /// <summary>The rigid bodies of asset <paramref name="assetIndex"/>.</summary>
    public Span<RigidBodyData> GetAssetRigidBodies(int assetIndex)
    {
        var a = Assets[assetIndex];
        return AssetRigidBodies.AsSpan(a.FirstRigidBody, a.RigidBodyCount);
    }

    /// <summary>The markers of asset <paramref name="assetIndex"/>.</summary>
    public Span<LabeledMarker> GetAssetMarkers(int assetIndex)
    {
        var a = Assets[assetIndex];
        return AssetMarkers.AsSpan(a.FirstMarker, a.MarkerCount);
    }

    /// <summary>Copies every section and scalar of <paramref name="source"/> (no allocation once capacity suffices).</summary>
    public void CopyFrom(FrameOfData source)
    {
        ArgumentNullException.ThrowIfNull(source);
        FrameNumber = source.FrameNumber;
        MarkerSets.CopyFrom(source.MarkerSets);
        MarkerSetMarkers.CopyFrom(source.MarkerSetMarkers);
        OtherMarkers.CopyFrom(source.OtherMarkers);
        RigidBodies.CopyFrom(source.RigidBodies);
        RigidBodyMarkers.CopyFrom(source.RigidBodyMarkers);
        Skeletons.CopyFrom(source.Skeletons);
        SkeletonBones.CopyFrom(source.SkeletonBones);
        Assets.CopyFrom(source.Assets);
        AssetRigidBodies.CopyFrom(source.AssetRigidBodies);
        AssetMarkers.CopyFrom(source.AssetMarkers);
        LabeledMarkers.CopyFrom(source.LabeledMarkers);
        ForcePlates.CopyFrom(source.ForcePlates);
        Devices.CopyFrom(source.Devices);
        Latency = source.Latency;
        Timecode = source.Timecode;
        TimecodeSubframe = source.TimecodeSubframe;
        Timestamp = source.Timestamp;
        CameraMidExposureTimestamp = source.CameraMidExposureTimestamp;
        CameraDataReceivedTimestamp = source.CameraDataReceivedTimestamp;
        TransmitTimestamp = source.TransmitTimestamp;
        PrecisionTimestampSeconds = source.PrecisionTimestampSeconds;
        PrecisionTimestampFractionalSeconds = source.PrecisionTimestampFractionalSeconds;
        Params = source.Params;
        EndOfDataTag = source.EndOfDataTag;
    }

    /// <summary>
    /// Decodes a frame payload (header already removed) into <paramref name="destination"/>, replacing its
    /// content. Never throws on malformed input: returns the reason and leaves the destination partly filled.
    /// Allocates nothing in steady state.
    /// </summary>
    /// <param name="payload">The payload bytes.</param>
    /// <param name="version">The negotiated NatNet version.</param>
    /// <param name="destination">The reusable frame to fill.</param>
    /// <param name="consumed">Bytes of the payload used (equal to its length for a well-formed frame).</param>
    public static NatNetReadResult TryRead(ReadOnlySpan<byte> payload, NatNetVersion version, FrameOfData destination, out int consumed)
    {
        ArgumentNullException.ThrowIfNull(destination);
        return FrameOfDataReader.Read(payload, version, destination, out consumed);
    }

    /// <summary>
    /// Encodes the frame as one packet for <paramref name="version"/>. Sections the version has no place for
    /// (skeletons before 2.1, labeled markers before 2.3, force plates before 2.9, devices before 2.11,
    /// assets before 4.1, rigid-body markers from 3.0) are left out, as Motive does for an older bitstream.
    /// Allocates nothing. A payload over 65,503 bytes is reported as <see cref="NatNetWriteStatus.PayloadTooLarge"/>.
    /// </summary>
    public NatNetWriteResult TryWrite(Span<byte> destination, NatNetVersion version) =>
        FrameOfDataWriter.Write(this, destination, version);
}
