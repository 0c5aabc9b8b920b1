namespace MarkerRepair.NatNet.Protocol;

/// <summary>Encodes NAT_MODELDEF per version.</summary>
internal static class ModelDefinitionsWriter
{
    public static NatNetWriteResult Write(ModelDefinitionsMessage message, Span<byte> destination, NatNetVersion version)
    {
        if (!version.IsSupported)
        {
            return new NatNetWriteResult(NatNetWriteStatus.UnsupportedVersion, 0, "ModelDef.Version");
        }
        var w = new NatNetSpanWriter(destination, NatNetMessageId.ModelDef);
        var sized = version.IsAtLeast(4, 1);
        var descriptions = message.Descriptions ?? [];
        var count = 0;
        foreach (var d in descriptions)
        {
            if (d is not null && ModelDefinitionsMessage.IsSupported(d.Type, version))
            {
                count++;
            }
        }
        w.WriteInt32(count, "ModelDef.Count");
        foreach (var d in descriptions)
        {
            if (d is null || !ModelDefinitionsMessage.IsSupported(d.Type, version))
            {
                continue;
            }
            w.WriteInt32(d is UnknownDescription u ? u.TypeCode : (int)d.Type, "ModelDef.Type");
            var at = sized ? w.ReserveInt32("ModelDef.ByteCount") : -1;
            switch (d)
            {
                case MarkerSetDescription ms:
                    w.WriteCString(ms.Name, "ModelDef.MarkerSet.Name");
                    WriteStrings(ref w, ms.MarkerNames, "ModelDef.MarkerSet.MarkerName");
                    break;
                case RigidBodyDescription rb:
                    WriteRigidBody(ref w, rb, version);
                    break;
                case SkeletonDescription sk:
                    w.WriteCString(sk.Name, "ModelDef.Skeleton.Name");
                    w.WriteInt32(sk.Id, "ModelDef.Skeleton.Id");
                    WriteRigidBodies(ref w, sk.Bones, version);
                    break;
                case ForcePlateDescription fp:
                    WriteForcePlate(ref w, fp);
                    break;
                case DeviceDescription dev:
                    w.WriteInt32(dev.Id, "ModelDef.Device.Id");
                    w.WriteCString(dev.Name, "ModelDef.Device.Name");
                    w.WriteCString(dev.SerialNumber, "ModelDef.Device.SerialNumber");
                    w.WriteInt32(dev.DeviceType, "ModelDef.Device.DeviceType");
                    w.WriteInt32(dev.ChannelDataType, "ModelDef.Device.ChannelDataType");
                    WriteStrings(ref w, dev.ChannelNames, "ModelDef.Device.ChannelName");
                    break;
                case CameraDescription cam:
                    w.WriteCString(cam.Name, "ModelDef.Camera.Name");
                    w.WriteVector3(cam.Position, "ModelDef.Camera.Position");
                    w.WriteQuaternion(cam.Orientation, "ModelDef.Camera.Orientation");
                    break;
                case AssetDescription asset:
                    WriteAsset(ref w, asset, version);
                    break;
                case UnknownDescription unknown:
                    w.WriteBytes(unknown.Data.Span, "ModelDef.Unknown");
                    break;
                default:
                    w.Fail(NatNetWriteStatus.InvalidValue, "ModelDef.Type");
                    break;
            }
            if (at >= 0)
            {
                w.PatchByteCountSince(at);
            }
        }
        return w.Finish();
    }

    private static void WriteStrings(ref NatNetSpanWriter w, IReadOnlyList<string>? values, string field)
    {
        var n = values?.Count ?? 0;
        w.WriteInt32(n, field);
        for (var i = 0; i < n; i++)
        {
            w.WriteCString(values![i], field);
        }
    }

    private static void WriteRigidBodies(ref NatNetSpanWriter w, IReadOnlyList<RigidBodyDescription>? bodies, NatNetVersion version)
    {
        var n = bodies?.Count ?? 0;
        w.WriteInt32(n, "ModelDef.RigidBodyCount");
        for (var i = 0; i < n; i++)
        {
            WriteRigidBody(ref w, bodies![i], version);
        }
    }

    private static void WriteRigidBody(ref NatNetSpanWriter w, RigidBodyDescription rb, NatNetVersion version)
    {
        w.WriteCString(rb.Name, "ModelDef.RigidBody.Name");
        w.WriteInt32(rb.Id, "ModelDef.RigidBody.Id");
        w.WriteInt32(rb.ParentId, "ModelDef.RigidBody.ParentId");
        w.WriteVector3(rb.Offset, "ModelDef.RigidBody.Offset");
        if (version.IsAtLeast(4, 2))
        {
            w.WriteQuaternion(rb.RotationOffset, "ModelDef.RigidBody.RotationOffset");
        }
        if (!version.IsAtLeast(3, 0))
        {
            return;
        }
        var markers = rb.Markers ?? [];
        w.WriteInt32(markers.Count, "ModelDef.RigidBody.MarkerCount");
        for (var i = 0; i < markers.Count; i++)
        {
            w.WriteVector3(markers[i].Offset, "ModelDef.RigidBody.MarkerOffset");
        }
        for (var i = 0; i < markers.Count; i++)
        {
            w.WriteInt32(markers[i].ActiveLabel, "ModelDef.RigidBody.MarkerActiveLabel");
        }
        if (version.IsAtLeast(4, 0))
        {
            for (var i = 0; i < markers.Count; i++)
            {
                w.WriteCString(markers[i].Name, "ModelDef.RigidBody.MarkerName");
            }
        }
    }

    private static void WriteForcePlate(ref NatNetSpanWriter w, ForcePlateDescription fp)
    {
        if (fp.CalibrationMatrix is null || fp.CalibrationMatrix.Count != ForcePlateDescription.CalibrationValues
            || fp.Corners is null || fp.Corners.Count != ForcePlateDescription.CornerCount)
        {
            w.Fail(NatNetWriteStatus.InvalidValue, "ModelDef.ForcePlate.CalibrationMatrix/Corners");
            return;
        }
        w.WriteInt32(fp.Id, "ModelDef.ForcePlate.Id");
        w.WriteCString(fp.SerialNumber, "ModelDef.ForcePlate.SerialNumber");
        w.WriteSingle(fp.Width, "ModelDef.ForcePlate.Width");
        w.WriteSingle(fp.Length, "ModelDef.ForcePlate.Length");
        w.WriteVector3(fp.Origin, "ModelDef.ForcePlate.Origin");
        for (var i = 0; i < ForcePlateDescription.CalibrationValues; i++)
        {
            w.WriteSingle(fp.CalibrationMatrix[i], "ModelDef.ForcePlate.CalibrationMatrix");
        }
        for (var i = 0; i < ForcePlateDescription.CornerCount; i++)
        {
            w.WriteVector3(fp.Corners[i], "ModelDef.ForcePlate.Corners");
        }
        w.WriteInt32(fp.PlateType, "ModelDef.ForcePlate.PlateType");
        w.WriteInt32(fp.ChannelDataType, "ModelDef.ForcePlate.ChannelDataType");
        WriteStrings(ref w, fp.ChannelNames, "ModelDef.ForcePlate.ChannelName");
    }

    private static void WriteAsset(ref NatNetSpanWriter w, AssetDescription asset, NatNetVersion version)
    {
        w.WriteCString(asset.Name, "ModelDef.Asset.Name");
        w.WriteInt32(asset.AssetType, "ModelDef.Asset.AssetType");
        w.WriteInt32(asset.Id, "ModelDef.Asset.Id");
        WriteRigidBodies(ref w, asset.RigidBodies, version);
        var markers = asset.Markers ?? [];
        w.WriteInt32(markers.Count, "ModelDef.Asset.MarkerCount");
        for (var i = 0; i < markers.Count; i++)
        {
            var m = markers[i];
            w.WriteCString(m.Name, "ModelDef.Asset.Marker.Name");
            w.WriteInt32(m.Id, "ModelDef.Asset.Marker.Id");
            w.WriteVector3(m.Position, "ModelDef.Asset.Marker.Position");
            w.WriteSingle(m.Size, "ModelDef.Asset.Marker.Size");
            w.WriteInt16(m.Params, "ModelDef.Asset.Marker.Params");
        }
    }
}
