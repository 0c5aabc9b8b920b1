namespace MarkerRepair.NatNet.Protocol;

/// <summary>Decodes NAT_FRAMEOFDATA payloads per version into a reusable <see cref="FrameOfData"/>.</summary>
internal static class FrameOfDataReader
{
    // Smallest wire sizes, used to reject lying counts before looping or growing arrays.
    private const int MinMarkerSetBytes = 1 + 4;
    private const int MinRigidBodyBytes = 4 + 12 + 16;
    private const int MinSkeletonBytes = 4 + 4;
    private const int MinAssetBytes = 4 + 4 + 4;
    private const int AssetRigidBodyBytes = 4 + 12 + 16 + 4 + 2;
    private const int AssetMarkerBytes = 4 + 12 + 4 + 2 + 4;
    private const int MinAnalogBytes = 4 + 4;

    public static NatNetReadResult Read(ReadOnlySpan<byte> payload, NatNetVersion version, FrameOfData frame, out int consumed)
    {
        consumed = 0;
        frame.Clear();
        if (!version.IsSupported)
        {
            return NatNetReadResult.Fail(NatNetReadStatus.UnsupportedVersion, "FrameOfData.Version", 0);
        }
        var r = new NatNetSpanReader(payload);
        var sized = version.IsAtLeast(4, 1);

        frame.FrameNumber = r.ReadInt32("FrameOfData.FrameNumber");
        ReadMarkerSets(ref r, sized, frame);
        ReadOtherMarkers(ref r, sized, frame);
        ReadRigidBodies(ref r, version, sized, frame);
        if (version.IsAtLeast(2, 1))
        {
            ReadSkeletons(ref r, version, sized, frame);
        }
        if (version.IsAtLeast(4, 1))
        {
            ReadAssets(ref r, sized, frame);
        }
        if (version.IsAtLeast(2, 3))
        {
            ReadLabeledMarkers(ref r, version, sized, frame);
        }
        if (version.IsAtLeast(2, 9))
        {
            ReadAnalog(ref r, sized, frame.ForcePlates, "FrameOfData.ForcePlates.Count", "FrameOfData.ForcePlates.ByteCount");
        }
        if (version.IsAtLeast(2, 11))
        {
            ReadAnalog(ref r, sized, frame.Devices, "FrameOfData.Devices.Count", "FrameOfData.Devices.ByteCount");
        }
        ReadSuffix(ref r, version, frame);
        if (r.Failed)
        {
            return r.Result;
        }
        consumed = r.Position;
        return NatNetReadResult.Success;
    }

    private static int BeginSection(ref NatNetSpanReader r, bool sized, string field)
    {
        if (!sized)
        {
            return -1;
        }
        var at = r.Position;
        var size = r.ReadInt32(field);
        if (r.Failed)
        {
            return -1;
        }
        if (size < 0 || size > r.Remaining)
        {
            r.Fail(NatNetReadStatus.InvalidCount, field, at);
            return -1;
        }
        return r.Position + size;
    }

    private static void EndSection(ref NatNetSpanReader r, int end, string field)
    {
        if (end >= 0 && !r.Failed && r.Position != end)
        {
            r.Fail(NatNetReadStatus.SectionSizeMismatch, field);
        }
    }

    private static void ReadMarkerSets(ref NatNetSpanReader r, bool sized, FrameOfData frame)
    {
        var count = r.ReadCount("FrameOfData.MarkerSets.Count", MinMarkerSetBytes);
        var end = BeginSection(ref r, sized, "FrameOfData.MarkerSets.ByteCount");
        for (var i = 0; i < count && !r.Failed; i++)
        {
            var nameBytes = r.ReadCString("FrameOfData.MarkerSets.Name");
            var markers = r.ReadCount("FrameOfData.MarkerSets.MarkerCount", 12);
            if (r.Failed)
            {
                break;
            }
            var name = NatNetText.Reuse(nameBytes, frame.MarkerSets.PeekSlot(i).Name);
            var first = frame.MarkerSetMarkers.Count;
            r.ReadVector3s(frame.MarkerSetMarkers.Append(markers), "FrameOfData.MarkerSets.Position");
            frame.MarkerSets.Add(new FrameMarkerSet(name, first, markers));
        }
        EndSection(ref r, end, "FrameOfData.MarkerSets.ByteCount");
    }

    private static void ReadOtherMarkers(ref NatNetSpanReader r, bool sized, FrameOfData frame)
    {
        var count = r.ReadCount("FrameOfData.OtherMarkers.Count", 12);
        var end = BeginSection(ref r, sized, "FrameOfData.OtherMarkers.ByteCount");
        if (r.Failed)
        {
            return;
        }
        r.ReadVector3s(frame.OtherMarkers.Append(count), "FrameOfData.OtherMarkers.Position");
        EndSection(ref r, end, "FrameOfData.OtherMarkers.ByteCount");
    }

    private static void ReadRigidBodies(ref NatNetSpanReader r, NatNetVersion version, bool sized, FrameOfData frame)
    {
        var count = r.ReadCount("FrameOfData.RigidBodies.Count", MinRigidBodyBytes);
        var end = BeginSection(ref r, sized, "FrameOfData.RigidBodies.ByteCount");
        if (r.Failed)
        {
            return;
        }
        var span = frame.RigidBodies.Append(count);
        for (var i = 0; i < span.Length; i++)
        {
            span[i] = ReadRigidBody(ref r, version, frame);
        }
        EndSection(ref r, end, "FrameOfData.RigidBodies.ByteCount");
    }

    /// <summary>One rigid body (also a skeleton bone) in the layout of <paramref name="version"/>.</summary>
    private static RigidBodyData ReadRigidBody(ref NatNetSpanReader r, NatNetVersion version, FrameOfData frame)
    {
        var id = r.ReadInt32("FrameOfData.RigidBody.Id");
        var position = r.ReadVector3("FrameOfData.RigidBody.Position");
        var orientation = r.ReadQuaternion("FrameOfData.RigidBody.Orientation");
        var firstMarker = 0;
        var markerCount = 0;
        if (version.Major < 3)
        {
            var withIds = version.IsAtLeast(2, 0);
            markerCount = r.ReadCount("FrameOfData.RigidBody.MarkerCount", withIds ? 20 : 12);
            if (r.Failed)
            {
                return default;
            }
            firstMarker = frame.RigidBodyMarkers.Count;
            var markers = frame.RigidBodyMarkers.Append(markerCount);
            for (var m = 0; m < markers.Length; m++)
            {
                markers[m] = new RigidBodyMarker(r.ReadVector3("FrameOfData.RigidBody.MarkerPosition"), 0, 0);
            }
            if (withIds)
            {
                for (var m = 0; m < markers.Length; m++)
                {
                    markers[m] = markers[m] with { Id = r.ReadInt32("FrameOfData.RigidBody.MarkerId") };
                }
                for (var m = 0; m < markers.Length; m++)
                {
                    markers[m] = markers[m] with { Size = r.ReadSingle("FrameOfData.RigidBody.MarkerSize") };
                }
            }
        }
        var meanError = version.IsAtLeast(2, 0) ? r.ReadSingle("FrameOfData.RigidBody.MeanError") : 0f;
        var flags = version.IsAtLeast(2, 6) ? (RigidBodyParams)r.ReadInt16("FrameOfData.RigidBody.Params") : RigidBodyParams.None;
        return new RigidBodyData(id, position, orientation, meanError, flags, firstMarker, markerCount);
    }

    private static void ReadSkeletons(ref NatNetSpanReader r, NatNetVersion version, bool sized, FrameOfData frame)
    {
        var count = r.ReadCount("FrameOfData.Skeletons.Count", MinSkeletonBytes);
        var end = BeginSection(ref r, sized, "FrameOfData.Skeletons.ByteCount");
        for (var i = 0; i < count && !r.Failed; i++)
        {
            var id = r.ReadInt32("FrameOfData.Skeletons.Id");
            var bones = r.ReadCount("FrameOfData.Skeletons.BoneCount", MinRigidBodyBytes);
            if (r.Failed)
            {
                break;
            }
            var first = frame.SkeletonBones.Count;
            var span = frame.SkeletonBones.Append(bones);
            for (var b = 0; b < span.Length; b++)
            {
                span[b] = ReadRigidBody(ref r, version, frame);
            }
            frame.Skeletons.Add(new SkeletonData(id, first, bones));
        }
        EndSection(ref r, end, "FrameOfData.Skeletons.ByteCount");
    }

    private static void ReadAssets(ref NatNetSpanReader r, bool sized, FrameOfData frame)
    {
        var count = r.ReadCount("FrameOfData.Assets.Count", MinAssetBytes);
        var end = BeginSection(ref r, sized, "FrameOfData.Assets.ByteCount");
        for (var i = 0; i < count && !r.Failed; i++)
        {
            var id = r.ReadInt32("FrameOfData.Assets.Id");
            var bodies = r.ReadCount("FrameOfData.Assets.RigidBodyCount", AssetRigidBodyBytes);
            if (r.Failed)
            {
                break;
            }
            var firstBody = frame.AssetRigidBodies.Count;
            var bodySpan = frame.AssetRigidBodies.Append(bodies);
            for (var b = 0; b < bodySpan.Length; b++)
            {
                var rbId = r.ReadInt32("FrameOfData.Assets.RigidBody.Id");
                var pos = r.ReadVector3("FrameOfData.Assets.RigidBody.Position");
                var rot = r.ReadQuaternion("FrameOfData.Assets.RigidBody.Orientation");
                var err = r.ReadSingle("FrameOfData.Assets.RigidBody.MeanError");
                var flags = (RigidBodyParams)r.ReadInt16("FrameOfData.Assets.RigidBody.Params");
                bodySpan[b] = new RigidBodyData(rbId, pos, rot, err, flags);
            }
            var markers = r.ReadCount("FrameOfData.Assets.MarkerCount", AssetMarkerBytes);
            if (r.Failed)
            {
                break;
            }
            var firstMarker = frame.AssetMarkers.Count;
            var markerSpan = frame.AssetMarkers.Append(markers);
            for (var m = 0; m < markerSpan.Length; m++)
            {
                markerSpan[m] = ReadMarker(ref r, true, true);
            }
            frame.Assets.Add(new AssetData(id, firstBody, bodies, firstMarker, markers));
        }
        EndSection(ref r, end, "FrameOfData.Assets.ByteCount");
    }

    private static LabeledMarker ReadMarker(ref NatNetSpanReader r, bool withParams, bool withResidual)
    {
        var id = r.ReadInt32("FrameOfData.LabeledMarker.Id");
        var pos = r.ReadVector3("FrameOfData.LabeledMarker.Position");
        var size = r.ReadSingle("FrameOfData.LabeledMarker.Size");
        var flags = withParams ? (LabeledMarkerParams)r.ReadInt16("FrameOfData.LabeledMarker.Params") : LabeledMarkerParams.None;
        var residual = withResidual ? r.ReadSingle("FrameOfData.LabeledMarker.Residual") : 0f;
        return new LabeledMarker(id, pos, size, flags, residual);
    }

    private static void ReadLabeledMarkers(ref NatNetSpanReader r, NatNetVersion version, bool sized, FrameOfData frame)
    {
        var withParams = version.IsAtLeast(2, 6);
        var withResidual = version.IsAtLeast(3, 0);
        var bytes = 20 + (withParams ? 2 : 0) + (withResidual ? 4 : 0);
        var count = r.ReadCount("FrameOfData.LabeledMarkers.Count", bytes);
        var end = BeginSection(ref r, sized, "FrameOfData.LabeledMarkers.ByteCount");
        if (r.Failed)
        {
            return;
        }
        var span = frame.LabeledMarkers.Append(count);
        for (var i = 0; i < span.Length; i++)
        {
            span[i] = ReadMarker(ref r, withParams, withResidual);
        }
        EndSection(ref r, end, "FrameOfData.LabeledMarkers.ByteCount");
    }

    private static void ReadAnalog(ref NatNetSpanReader r, bool sized, AnalogSection section, string countField, string sizeField)
    {
        var count = r.ReadCount(countField, MinAnalogBytes);
        var end = BeginSection(ref r, sized, sizeField);
        for (var i = 0; i < count && !r.Failed; i++)
        {
            var id = r.ReadInt32("FrameOfData.Analog.Id");
            var channels = r.ReadCount("FrameOfData.Analog.ChannelCount", 4);
            if (r.Failed)
            {
                break;
            }
            var firstChannel = section.Channels.Count;
            var channelSpan = section.Channels.Append(channels);
            for (var c = 0; c < channelSpan.Length; c++)
            {
                var samples = r.ReadCount("FrameOfData.Analog.SampleCount", 4);
                if (r.Failed)
                {
                    channelSpan[c] = default;
                    continue;
                }
                var firstSample = section.Samples.Count;
                var sampleSpan = section.Samples.Append(samples);
                for (var s = 0; s < sampleSpan.Length; s++)
                {
                    sampleSpan[s] = r.ReadSingle("FrameOfData.Analog.Sample");
                }
                channelSpan[c] = new AnalogChannel(firstSample, samples);
            }
            section.Entries.Add(new AnalogDeviceData(id, firstChannel, channels));
        }
        EndSection(ref r, end, sizeField);
    }

    private static void ReadSuffix(ref NatNetSpanReader r, NatNetVersion version, FrameOfData frame)
    {
        if (version.Major < 3)
        {
            frame.Latency = r.ReadSingle("FrameOfData.Latency");
        }
        frame.Timecode = r.ReadUInt32("FrameOfData.Timecode");
        frame.TimecodeSubframe = r.ReadUInt32("FrameOfData.TimecodeSubframe");
        if (version.IsAtLeast(2, 7))
        {
            frame.Timestamp = r.ReadDouble("FrameOfData.Timestamp");
        }
        else if (version.IsAtLeast(2, 6))
        {
            frame.Timestamp = r.ReadSingle("FrameOfData.Timestamp");
        }
        if (version.IsAtLeast(3, 0))
        {
            frame.CameraMidExposureTimestamp = r.ReadInt64("FrameOfData.CameraMidExposureTimestamp");
            frame.CameraDataReceivedTimestamp = r.ReadInt64("FrameOfData.CameraDataReceivedTimestamp");
            frame.TransmitTimestamp = r.ReadInt64("FrameOfData.TransmitTimestamp");
        }
        if (version.IsAtLeast(4, 1))
        {
            frame.PrecisionTimestampSeconds = r.ReadUInt32("FrameOfData.PrecisionTimestampSeconds");
            frame.PrecisionTimestampFractionalSeconds = r.ReadUInt32("FrameOfData.PrecisionTimestampFractionalSeconds");
        }
        if (version.IsAtLeast(2, 6))
        {
            frame.Params = (FrameParams)r.ReadInt16("FrameOfData.Params");
        }
        frame.EndOfDataTag = r.ReadInt32("FrameOfData.EndOfDataTag");
    }
}
