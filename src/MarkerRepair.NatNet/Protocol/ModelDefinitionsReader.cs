using System.Numerics;

namespace MarkerRepair.NatNet.Protocol;

/// <summary>Decodes NAT_MODELDEF payloads per version. Counts are checked against the remaining bytes before any list is allocated.</summary>
internal static class ModelDefinitionsReader
{
    private const int MinRigidBodyDescriptionBytes = 1 + 4 + 4 + 12;
    private const int ForcePlateFixedBytes = 4 + 4 + 12 + (ForcePlateDescription.CalibrationValues * 4) + (ForcePlateDescription.CornerCount * 12) + 4 + 4 + 4;

    public static NatNetReadResult Read(ReadOnlySpan<byte> payload, NatNetVersion version, out ModelDefinitionsMessage value, out int consumed)
    {
        value = null!;
        consumed = 0;
        if (!version.IsSupported)
        {
            return NatNetReadResult.Fail(NatNetReadStatus.UnsupportedVersion, "ModelDef.Version", 0);
        }
        var r = new NatNetSpanReader(payload);
        var sized = version.IsAtLeast(4, 1);
        var count = r.ReadCount("ModelDef.Count", sized ? 9 : 5);
        var list = new List<DataDescription>(Math.Min(count, 64));
        for (var i = 0; i < count && !r.Failed; i++)
        {
            var typeAt = r.Position;
            var type = r.ReadInt32("ModelDef.Type");
            var end = -1;
            if (sized)
            {
                var sizeAt = r.Position;
                var size = r.ReadInt32("ModelDef.ByteCount");
                if (!r.Failed && (size < 0 || size > r.Remaining))
                {
                    r.Fail(NatNetReadStatus.InvalidCount, "ModelDef.ByteCount", sizeAt);
                }
                end = r.Position + size;
            }
            if (r.Failed)
            {
                break;
            }
            DataDescription? d = (DataDescriptionType)type switch
            {
                DataDescriptionType.MarkerSet => ReadMarkerSet(ref r),
                DataDescriptionType.RigidBody => ReadRigidBody(ref r, version),
                DataDescriptionType.Skeleton => ReadSkeleton(ref r, version),
                DataDescriptionType.ForcePlate => ReadForcePlate(ref r),
                DataDescriptionType.Device => ReadDevice(ref r),
                DataDescriptionType.Camera => ReadCamera(ref r),
                DataDescriptionType.Asset => ReadAsset(ref r, version),
                _ => null,
            };
            if (d is null && !r.Failed)
            {
                if (!sized)
                {
                    r.Fail(NatNetReadStatus.InvalidValue, "ModelDef.Type", typeAt);
                    break;
                }
                d = new UnknownDescription(type, r.ReadBytes(end - r.Position, "ModelDef.Unknown").ToArray());
            }
            if (sized && !r.Failed && r.Position != end)
            {
                r.Fail(NatNetReadStatus.SectionSizeMismatch, "ModelDef.ByteCount", typeAt + 4);
            }
            if (r.Failed)
            {
                break;
            }
            list.Add(d!);
        }
        if (r.Failed)
        {
            return r.Result;
        }
        value = new ModelDefinitionsMessage(list);
        consumed = r.Position;
        return NatNetReadResult.Success;
    }

    private static string[] ReadStrings(ref NatNetSpanReader r, string countField, string field)
    {
        var n = r.ReadCount(countField, 1);
        if (r.Failed || n == 0)
        {
            return [];
        }
        var names = new string[n];
        for (var i = 0; i < n; i++)
        {
            names[i] = r.ReadString(field);
        }
        return names;
    }

    private static MarkerSetDescription ReadMarkerSet(ref NatNetSpanReader r)
    {
        var name = r.ReadString("ModelDef.MarkerSet.Name");
        var names = ReadStrings(ref r, "ModelDef.MarkerSet.MarkerCount", "ModelDef.MarkerSet.MarkerName");
        return new MarkerSetDescription(name, names);
    }

    internal static RigidBodyDescription ReadRigidBody(ref NatNetSpanReader r, NatNetVersion version)
    {
        var name = r.ReadString("ModelDef.RigidBody.Name");
        var id = r.ReadInt32("ModelDef.RigidBody.Id");
        var parent = r.ReadInt32("ModelDef.RigidBody.ParentId");
        var offset = r.ReadVector3("ModelDef.RigidBody.Offset");
        var rotation = version.IsAtLeast(4, 2) ? r.ReadQuaternion("ModelDef.RigidBody.RotationOffset") : Quaternion.Identity;
        RigidBodyMarkerDescription[] markers = [];
        if (version.IsAtLeast(3, 0))
        {
            var withNames = version.IsAtLeast(4, 0);
            var n = r.ReadCount("ModelDef.RigidBody.MarkerCount", withNames ? 17 : 16);
            if (!r.Failed && n > 0)
            {
                var offsets = new Vector3[n];
                for (var i = 0; i < n; i++)
                {
                    offsets[i] = r.ReadVector3("ModelDef.RigidBody.MarkerOffset");
                }
                var labels = new int[n];
                for (var i = 0; i < n; i++)
                {
                    labels[i] = r.ReadInt32("ModelDef.RigidBody.MarkerActiveLabel");
                }
                markers = new RigidBodyMarkerDescription[n];
                for (var i = 0; i < n; i++)
                {
                    var markerName = withNames ? r.ReadString("ModelDef.RigidBody.MarkerName") : string.Empty;
                    markers[i] = new RigidBodyMarkerDescription(offsets[i], labels[i], markerName);
                }
            }
        }
        return new RigidBodyDescription(name, id, parent, offset, markers) { RotationOffset = rotation };
    }

    private static RigidBodyDescription[] ReadRigidBodies(ref NatNetSpanReader r, NatNetVersion version, string countField)
    {
        var n = r.ReadCount(countField, MinRigidBodyDescriptionBytes);
        if (r.Failed || n == 0)
        {
            return [];
        }
        var bodies = new RigidBodyDescription[n];
        for (var i = 0; i < n && !r.Failed; i++)
        {
            bodies[i] = ReadRigidBody(ref r, version);
        }
        return bodies;
    }

    private static SkeletonDescription ReadSkeleton(ref NatNetSpanReader r, NatNetVersion version)
    {
        var name = r.ReadString("ModelDef.Skeleton.Name");
        var id = r.ReadInt32("ModelDef.Skeleton.Id");
        var bones = ReadRigidBodies(ref r, version, "ModelDef.Skeleton.BoneCount");
        return new SkeletonDescription(name, id, bones);
    }

    private static ForcePlateDescription? ReadForcePlate(ref NatNetSpanReader r)
    {
        var id = r.ReadInt32("ModelDef.ForcePlate.Id");
        var serial = r.ReadString("ModelDef.ForcePlate.SerialNumber");
        if (!r.Failed && r.Remaining < ForcePlateFixedBytes - 4)
        {
            r.Fail(NatNetReadStatus.Truncated, "ModelDef.ForcePlate");
            return null;
        }
        var width = r.ReadSingle("ModelDef.ForcePlate.Width");
        var length = r.ReadSingle("ModelDef.ForcePlate.Length");
        var origin = r.ReadVector3("ModelDef.ForcePlate.Origin");
        var cal = new float[ForcePlateDescription.CalibrationValues];
        for (var i = 0; i < cal.Length; i++)
        {
            cal[i] = r.ReadSingle("ModelDef.ForcePlate.CalibrationMatrix");
        }
        var corners = new Vector3[ForcePlateDescription.CornerCount];
        for (var i = 0; i < corners.Length; i++)
        {
            corners[i] = r.ReadVector3("ModelDef.ForcePlate.Corners");
        }
        var plateType = r.ReadInt32("ModelDef.ForcePlate.PlateType");
        var dataType = r.ReadInt32("ModelDef.ForcePlate.ChannelDataType");
        var channels = ReadStrings(ref r, "ModelDef.ForcePlate.ChannelCount", "ModelDef.ForcePlate.ChannelName");
        return new ForcePlateDescription(id, serial, width, length, origin, cal, corners, plateType, dataType, channels);
    }

    private static DeviceDescription ReadDevice(ref NatNetSpanReader r)
    {
        var id = r.ReadInt32("ModelDef.Device.Id");
        var name = r.ReadString("ModelDef.Device.Name");
        var serial = r.ReadString("ModelDef.Device.SerialNumber");
        var deviceType = r.ReadInt32("ModelDef.Device.DeviceType");
        var dataType = r.ReadInt32("ModelDef.Device.ChannelDataType");
        var channels = ReadStrings(ref r, "ModelDef.Device.ChannelCount", "ModelDef.Device.ChannelName");
        return new DeviceDescription(id, name, serial, deviceType, dataType, channels);
    }

    private static CameraDescription ReadCamera(ref NatNetSpanReader r)
    {
        var name = r.ReadString("ModelDef.Camera.Name");
        var position = r.ReadVector3("ModelDef.Camera.Position");
        var orientation = r.ReadQuaternion("ModelDef.Camera.Orientation");
        return new CameraDescription(name, position, orientation);
    }

    private static AssetDescription ReadAsset(ref NatNetSpanReader r, NatNetVersion version)
    {
        var name = r.ReadString("ModelDef.Asset.Name");
        var assetType = r.ReadInt32("ModelDef.Asset.AssetType");
        var id = r.ReadInt32("ModelDef.Asset.Id");
        var bodies = ReadRigidBodies(ref r, version, "ModelDef.Asset.RigidBodyCount");
        var n = r.ReadCount("ModelDef.Asset.MarkerCount", 1 + 4 + 12 + 4 + 2);
        AssetMarkerDescription[] markers = [];
        if (!r.Failed && n > 0)
        {
            markers = new AssetMarkerDescription[n];
            for (var i = 0; i < n && !r.Failed; i++)
            {
                var markerName = r.ReadString("ModelDef.Asset.Marker.Name");
                var markerId = r.ReadInt32("ModelDef.Asset.Marker.Id");
                var position = r.ReadVector3("ModelDef.Asset.Marker.Position");
                var size = r.ReadSingle("ModelDef.Asset.Marker.Size");
                var flags = r.ReadInt16("ModelDef.Asset.Marker.Params");
                markers[i] = new AssetMarkerDescription(markerName, markerId, position, size, flags);
            }
        }
        return new AssetDescription(name, assetType, id, bodies, markers);
    }
}
