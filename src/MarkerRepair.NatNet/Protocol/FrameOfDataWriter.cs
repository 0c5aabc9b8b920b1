namespace MarkerRepair.NatNet.Protocol;

/// <summary>Encodes a <see cref="FrameOfData"/> as NAT_FRAMEOFDATA for a version. Allocation-free.</summary>
internal static class FrameOfDataWriter
{
    public static NatNetWriteResult Write(FrameOfData frame, Span<byte> destination, NatNetVersion version)
    {
        if (!version.IsSupported)
        {
            return new NatNetWriteResult(NatNetWriteStatus.UnsupportedVersion, 0, "FrameOfData.Version");
        }
        var w = new NatNetSpanWriter(destination, NatNetMessageId.FrameOfData);
        var sized = version.IsAtLeast(4, 1);

        w.WriteInt32(frame.FrameNumber, "FrameOfData.FrameNumber");
        WriteMarkerSets(ref w, sized, frame);

        w.WriteInt32(frame.OtherMarkers.Count, "FrameOfData.OtherMarkers.Count");
        var at = Begin(ref w, sized, "FrameOfData.OtherMarkers.ByteCount");
        w.WriteVector3s(frame.OtherMarkers.AsSpan(), "FrameOfData.OtherMarkers.Position");
        End(ref w, at);

        w.WriteInt32(frame.RigidBodies.Count, "FrameOfData.RigidBodies.Count");
        at = Begin(ref w, sized, "FrameOfData.RigidBodies.ByteCount");
        foreach (ref readonly var rb in frame.RigidBodies.AsSpan())
        {
            WriteRigidBody(ref w, version, frame, rb);
        }
        End(ref w, at);

        if (version.IsAtLeast(2, 1))
        {
            WriteSkeletons(ref w, version, sized, frame);
        }
        if (version.IsAtLeast(4, 1))
        {
            WriteAssets(ref w, sized, frame);
        }
        if (version.IsAtLeast(2, 3))
        {
            var withParams = version.IsAtLeast(2, 6);
            var withResidual = version.IsAtLeast(3, 0);
            w.WriteInt32(frame.LabeledMarkers.Count, "FrameOfData.LabeledMarkers.Count");
            at = Begin(ref w, sized, "FrameOfData.LabeledMarkers.ByteCount");
            foreach (ref readonly var m in frame.LabeledMarkers.AsSpan())
            {
                WriteMarker(ref w, m, withParams, withResidual);
            }
            End(ref w, at);
        }
        if (version.IsAtLeast(2, 9))
        {
            WriteAnalog(ref w, sized, frame.ForcePlates, "FrameOfData.ForcePlates");
        }
        if (version.IsAtLeast(2, 11))
        {
            WriteAnalog(ref w, sized, frame.Devices, "FrameOfData.Devices");
        }

        if (version.Major < 3)
        {
            w.WriteSingle(frame.Latency, "FrameOfData.Latency");
        }
        w.WriteUInt32(frame.Timecode, "FrameOfData.Timecode");
        w.WriteUInt32(frame.TimecodeSubframe, "FrameOfData.TimecodeSubframe");
        if (version.IsAtLeast(2, 7))
        {
            w.WriteDouble(frame.Timestamp, "FrameOfData.Timestamp");
        }
        else if (version.IsAtLeast(2, 6))
        {
            w.WriteSingle((float)frame.Timestamp, "FrameOfData.Timestamp");
        }
        if (version.IsAtLeast(3, 0))
        {
            w.WriteInt64(frame.CameraMidExposureTimestamp, "FrameOfData.CameraMidExposureTimestamp");
            w.WriteInt64(frame.CameraDataReceivedTimestamp, "FrameOfData.CameraDataReceivedTimestamp");
            w.WriteInt64(frame.TransmitTimestamp, "FrameOfData.TransmitTimestamp");
        }
        if (version.IsAtLeast(4, 1))
        {
            w.WriteUInt32(frame.PrecisionTimestampSeconds, "FrameOfData.PrecisionTimestampSeconds");
            w.WriteUInt32(frame.PrecisionTimestampFractionalSeconds, "FrameOfData.PrecisionTimestampFractionalSeconds");
        }
        if (version.IsAtLeast(2, 6))
        {
            w.WriteInt16((short)frame.Params, "FrameOfData.Params");
        }
        w.WriteInt32(frame.EndOfDataTag, "FrameOfData.EndOfDataTag");
        return w.Finish();
    }

    private static int Begin(ref NatNetSpanWriter w, bool sized, string field) => sized ? w.ReserveInt32(field) : -1;

    private static void End(ref NatNetSpanWriter w, int reservedAt)
    {
        if (reservedAt >= 0)
        {
            w.PatchByteCountSince(reservedAt);
        }
    }

    private static bool InRange(int first, int count, int total) =>
        first >= 0 && count >= 0 && (long)first + count <= total;

    private static void WriteMarkerSets(ref NatNetSpanWriter w, bool sized, FrameOfData frame)
    {
        w.WriteInt32(frame.MarkerSets.Count, "FrameOfData.MarkerSets.Count");
        var at = Begin(ref w, sized, "FrameOfData.MarkerSets.ByteCount");
        var positions = frame.MarkerSetMarkers.AsSpan();
        foreach (ref readonly var set in frame.MarkerSets.AsSpan())
        {
            if (!InRange(set.FirstMarker, set.MarkerCount, positions.Length))
            {
                w.Fail(NatNetWriteStatus.InvalidValue, "FrameOfData.MarkerSets.Range");
                return;
            }
            w.WriteCString(set.Name, "FrameOfData.MarkerSets.Name");
            w.WriteInt32(set.MarkerCount, "FrameOfData.MarkerSets.MarkerCount");
            w.WriteVector3s(positions.Slice(set.FirstMarker, set.MarkerCount), "FrameOfData.MarkerSets.Position");
        }
        End(ref w, at);
    }

    private static void WriteRigidBody(ref NatNetSpanWriter w, NatNetVersion version, FrameOfData frame, in RigidBodyData rb)
    {
        w.WriteInt32(rb.Id, "FrameOfData.RigidBody.Id");
        w.WriteVector3(rb.Position, "FrameOfData.RigidBody.Position");
        w.WriteQuaternion(rb.Orientation, "FrameOfData.RigidBody.Orientation");
        if (version.Major < 3)
        {
            var all = frame.RigidBodyMarkers.AsSpan();
            if (!InRange(rb.FirstLegacyMarker, rb.LegacyMarkerCount, all.Length))
            {
                w.Fail(NatNetWriteStatus.InvalidValue, "FrameOfData.RigidBody.MarkerRange");
                return;
            }
            var markers = all.Slice(rb.FirstLegacyMarker, rb.LegacyMarkerCount);
            w.WriteInt32(markers.Length, "FrameOfData.RigidBody.MarkerCount");
            foreach (ref readonly var m in markers)
            {
                w.WriteVector3(m.Position, "FrameOfData.RigidBody.MarkerPosition");
            }
            if (version.IsAtLeast(2, 0))
            {
                foreach (ref readonly var m in markers)
                {
                    w.WriteInt32(m.Id, "FrameOfData.RigidBody.MarkerId");
                }
                foreach (ref readonly var m in markers)
                {
                    w.WriteSingle(m.Size, "FrameOfData.RigidBody.MarkerSize");
                }
            }
        }
        if (version.IsAtLeast(2, 0))
        {
            w.WriteSingle(rb.MeanError, "FrameOfData.RigidBody.MeanError");
        }
        if (version.IsAtLeast(2, 6))
        {
            w.WriteInt16((short)rb.Params, "FrameOfData.RigidBody.Params");
        }
    }

    private static void WriteSkeletons(ref NatNetSpanWriter w, NatNetVersion version, bool sized, FrameOfData frame)
    {
        w.WriteInt32(frame.Skeletons.Count, "FrameOfData.Skeletons.Count");
        var at = Begin(ref w, sized, "FrameOfData.Skeletons.ByteCount");
        var bones = frame.SkeletonBones.AsSpan();
        foreach (ref readonly var s in frame.Skeletons.AsSpan())
        {
            if (!InRange(s.FirstBone, s.BoneCount, bones.Length))
            {
                w.Fail(NatNetWriteStatus.InvalidValue, "FrameOfData.Skeletons.Range");
                return;
            }
            w.WriteInt32(s.Id, "FrameOfData.Skeletons.Id");
            w.WriteInt32(s.BoneCount, "FrameOfData.Skeletons.BoneCount");
            foreach (ref readonly var b in bones.Slice(s.FirstBone, s.BoneCount))
            {
                WriteRigidBody(ref w, version, frame, b);
            }
        }
        End(ref w, at);
    }

    private static void WriteAssets(ref NatNetSpanWriter w, bool sized, FrameOfData frame)
    {
        w.WriteInt32(frame.Assets.Count, "FrameOfData.Assets.Count");
        var at = Begin(ref w, sized, "FrameOfData.Assets.ByteCount");
        var bodies = frame.AssetRigidBodies.AsSpan();
        var markers = frame.AssetMarkers.AsSpan();
        foreach (ref readonly var a in frame.Assets.AsSpan())
        {
            if (!InRange(a.FirstRigidBody, a.RigidBodyCount, bodies.Length) || !InRange(a.FirstMarker, a.MarkerCount, markers.Length))
            {
                w.Fail(NatNetWriteStatus.InvalidValue, "FrameOfData.Assets.Range");
                return;
            }
            w.WriteInt32(a.Id, "FrameOfData.Assets.Id");
            w.WriteInt32(a.RigidBodyCount, "FrameOfData.Assets.RigidBodyCount");
            foreach (ref readonly var rb in bodies.Slice(a.FirstRigidBody, a.RigidBodyCount))
            {
                w.WriteInt32(rb.Id, "FrameOfData.Assets.RigidBody.Id");
                w.WriteVector3(rb.Position, "FrameOfData.Assets.RigidBody.Position");
                w.WriteQuaternion(rb.Orientation, "FrameOfData.Assets.RigidBody.Orientation");
                w.WriteSingle(rb.MeanError, "FrameOfData.Assets.RigidBody.MeanError");
                w.WriteInt16((short)rb.Params, "FrameOfData.Assets.RigidBody.Params");
            }
            w.WriteInt32(a.MarkerCount, "FrameOfData.Assets.MarkerCount");
            foreach (ref readonly var m in markers.Slice(a.FirstMarker, a.MarkerCount))
            {
                WriteMarker(ref w, m, true, true);
            }
        }
        End(ref w, at);
    }

    private static void WriteMarker(ref NatNetSpanWriter w, in LabeledMarker m, bool withParams, bool withResidual)
    {
        w.WriteInt32(m.Id, "FrameOfData.LabeledMarker.Id");
        w.WriteVector3(m.Position, "FrameOfData.LabeledMarker.Position");
        w.WriteSingle(m.Size, "FrameOfData.LabeledMarker.Size");
        if (withParams)
        {
            w.WriteInt16((short)m.Params, "FrameOfData.LabeledMarker.Params");
        }
        if (withResidual)
        {
            w.WriteSingle(m.Residual, "FrameOfData.LabeledMarker.Residual");
        }
    }

    private static void WriteAnalog(ref NatNetSpanWriter w, bool sized, AnalogSection section, string field)
    {
        w.WriteInt32(section.Entries.Count, field);
        var at = Begin(ref w, sized, field);
        var channels = section.Channels.AsSpan();
        var samples = section.Samples.AsSpan();
        foreach (ref readonly var e in section.Entries.AsSpan())
        {
            if (!InRange(e.FirstChannel, e.ChannelCount, channels.Length))
            {
                w.Fail(NatNetWriteStatus.InvalidValue, field);
                return;
            }
            w.WriteInt32(e.Id, field);
            w.WriteInt32(e.ChannelCount, field);
            foreach (ref readonly var c in channels.Slice(e.FirstChannel, e.ChannelCount))
            {
                if (!InRange(c.FirstSample, c.SampleCount, samples.Length))
                {
                    w.Fail(NatNetWriteStatus.InvalidValue, field);
                    return;
                }
                w.WriteInt32(c.SampleCount, field);
                foreach (var s in samples.Slice(c.FirstSample, c.SampleCount))
                {
                    w.WriteSingle(s, field);
                }
            }
        }
        End(ref w, at);
    }
}
