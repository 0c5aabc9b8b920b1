namespace NatNetML;

/// <summary>
/// One mocap frame as the NatNetML API presents it. Positions in metres (Motive default units), Motive
/// axes (Y-up, right-handed). Every array may be longer than its count (<c>nMarkers</c>, ...): use the
/// count. The instance passed to <see cref="NatNetClientML.OnFrameReady"/> is reused for the next frame;
/// <see cref="NatNetClientML.GetLastFrameOfData"/> returns a copy that may be kept.
/// </summary>
public sealed class FrameOfMocapData
{
    /// <summary>Motive's frame number.</summary>
    public int iFrame { get; set; }

    /// <summary>Frame timestamp, seconds since the server started.</summary>
    public double fTimestamp { get; set; }

    /// <summary>Number of marker sets.</summary>
    public int nMarkerSets { get; set; }

    /// <summary>The marker sets.</summary>
    public MarkerSetData[] MarkerSets { get; set; } = [];

    /// <summary>Number of legacy "other" (unlabeled) markers.</summary>
    public int nOtherMarkers { get; set; }

    /// <summary>The legacy "other" markers.</summary>
    public Marker[] OtherMarkers { get; set; } = [];

    /// <summary>Number of rigid bodies.</summary>
    public int nRigidBodies { get; set; }

    /// <summary>The rigid bodies.</summary>
    public RigidBodyData[] RigidBodies { get; set; } = [];

    /// <summary>Number of skeletons.</summary>
    public int nSkeletons { get; set; }

    /// <summary>The skeletons.</summary>
    public SkeletonData[] Skeletons { get; set; } = [];

    /// <summary>Number of labeled markers.</summary>
    public int nMarkers { get; set; }

    /// <summary>The labeled markers (ids <c>model &lt;&lt; 16 | marker</c>, with params bits and residuals).</summary>
    public Marker[] LabeledMarkers { get; set; } = [];

    /// <summary>Number of force plates.</summary>
    public int nForcePlates { get; set; }

    /// <summary>The force plates.</summary>
    public ForcePlateData[] ForcePlates { get; set; } = [];

    /// <summary>Number of devices.</summary>
    public int nDevices { get; set; }

    /// <summary>The devices.</summary>
    public DeviceData[] Devices { get; set; } = [];

    /// <summary>SMPTE timecode, packed.</summary>
    public int Timecode { get; set; }

    /// <summary>Timecode sub-frame.</summary>
    public int TimecodeSubframe { get; set; }

    /// <summary>Camera mid-exposure time, server clock ticks (see <see cref="ServerDescription.HighResClockFrequency"/>).</summary>
    public ulong CameraMidExposureTimestamp { get; set; }

    /// <summary>When the server received the camera data, server clock ticks.</summary>
    public ulong CameraDataReceivedTimestamp { get; set; }

    /// <summary>When the server sent the frame, server clock ticks.</summary>
    public ulong TransmitTimestamp { get; set; }

    /// <summary>True when Motive was recording this frame.</summary>
    public bool bRecording { get; set; }

    /// <summary>True when the tracked models changed (call <see cref="NatNetClientML.GetDataDescriptions"/> again).</summary>
    public bool bTrackingModelsChanged { get; set; }
}
