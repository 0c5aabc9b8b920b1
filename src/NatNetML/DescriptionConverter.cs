using MarkerRepair.NatNet.Protocol;

namespace NatNetML;

/// <summary>Converts NAT_MODELDEF descriptions to the NatNetML definition classes (allocates; rare).</summary>
internal static class DescriptionConverter
{
    public static List<DataDescriptor> Convert(ModelDefinitionsMessage message)
    {
        var list = new List<DataDescriptor>(message.Descriptions.Count);
        foreach (var d in message.Descriptions)
        {
            switch (d)
            {
                case MarkerSetDescription ms:
                    list.Add(new MarkerSet { Name = ms.Name, nMarkers = ms.MarkerNames.Count, MarkerNames = [.. ms.MarkerNames] });
                    break;
                case RigidBodyDescription rb:
                    list.Add(ToRigidBody(rb));
                    break;
                case SkeletonDescription sk:
                    {
                        var bones = new RigidBody[sk.Bones.Count];
                        for (var i = 0; i < bones.Length; i++)
                        {
                            bones[i] = ToRigidBody(sk.Bones[i]);
                        }
                        list.Add(new Skeleton { Name = sk.Name, ID = sk.Id, nRigidBodies = bones.Length, RigidBodies = bones });
                        break;
                    }
                case ForcePlateDescription fp:
                    {
                        var plate = new ForcePlate
                        {
                            ID = fp.Id,
                            Serial = fp.SerialNumber,
                            Width = fp.Width,
                            Length = fp.Length,
                            OriginX = fp.Origin.X,
                            OriginY = fp.Origin.Y,
                            OriginZ = fp.Origin.Z,
                            PlateType = fp.PlateType,
                            ChannelDataType = fp.ChannelDataType,
                            ChannelCount = fp.ChannelNames.Count,
                            ChannelNames = [.. fp.ChannelNames],
                        };
                        for (var i = 0; i < Math.Min(144, fp.CalibrationMatrix.Count); i++)
                        {
                            plate.CalibrationMatrix[i / 12, i % 12] = fp.CalibrationMatrix[i];
                        }
                        for (var i = 0; i < Math.Min(4, fp.Corners.Count); i++)
                        {
                            plate.Corners[i, 0] = fp.Corners[i].X;
                            plate.Corners[i, 1] = fp.Corners[i].Y;
                            plate.Corners[i, 2] = fp.Corners[i].Z;
                        }
                        list.Add(plate);
                        break;
                    }
                case DeviceDescription dev:
                    list.Add(new Device
                    {
                        ID = dev.Id,
                        Name = dev.Name,
                        SerialNumber = dev.SerialNumber,
                        DeviceType = dev.DeviceType,
                        ChannelDataType = dev.ChannelDataType,
                        ChannelCount = dev.ChannelNames.Count,
                        ChannelNames = [.. dev.ChannelNames],
                    });
                    break;
                case CameraDescription cam:
                    list.Add(new Camera
                    {
                        Name = cam.Name,
                        x = cam.Position.X,
                        y = cam.Position.Y,
                        z = cam.Position.Z,
                        qx = cam.Orientation.X,
                        qy = cam.Orientation.Y,
                        qz = cam.Orientation.Z,
                        qw = cam.Orientation.W,
                    });
                    break;
                default:
                    // Assets (4.1+) and unknown types have no NatNetML class here.
                    break;
            }
        }
        return list;
    }

    private static RigidBody ToRigidBody(RigidBodyDescription rb)
    {
        var n = rb.Markers.Count;
        var body = new RigidBody
        {
            Name = rb.Name,
            ID = rb.Id,
            parentID = rb.ParentId,
            offsetx = rb.Offset.X,
            offsety = rb.Offset.Y,
            offsetz = rb.Offset.Z,
            nMarkers = n,
            MarkerPositions = new float[n, 3],
            MarkerRequiredLabels = new int[n],
            MarkerNames = new string[n],
        };
        for (var i = 0; i < n; i++)
        {
            var m = rb.Markers[i];
            body.MarkerPositions[i, 0] = m.Offset.X;
            body.MarkerPositions[i, 1] = m.Offset.Y;
            body.MarkerPositions[i, 2] = m.Offset.Z;
            body.MarkerRequiredLabels[i] = m.ActiveLabel;
            body.MarkerNames[i] = m.Name ?? string.Empty;
        }
        return body;
    }
}
