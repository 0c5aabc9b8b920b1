using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Deep comparison of model definitions (records hold lists, whose default equality is by reference).</summary>
internal static class ModelDefAssert
{
    public static void Equal(ModelDefinitionsMessage expected, ModelDefinitionsMessage actual)
    {
        Assert.Equal(expected.Descriptions.Count, actual.Descriptions.Count);
        for (var i = 0; i < expected.Descriptions.Count; i++)
        {
            Equal(expected.Descriptions[i], actual.Descriptions[i]);
        }
    }

    private static void Equal(DataDescription e, DataDescription a)
    {
        Assert.Equal(e.Type, a.Type);
        switch (e)
        {
            case MarkerSetDescription ms:
                var ams = Assert.IsType<MarkerSetDescription>(a);
                Assert.Equal(ms.Name, ams.Name);
                Assert.Equal(ms.MarkerNames, ams.MarkerNames);
                break;
            case RigidBodyDescription rb:
                Equal(rb, Assert.IsType<RigidBodyDescription>(a));
                break;
            case SkeletonDescription sk:
                var ask = Assert.IsType<SkeletonDescription>(a);
                Assert.Equal(sk.Name, ask.Name);
                Assert.Equal(sk.Id, ask.Id);
                Assert.Equal(sk.Bones.Count, ask.Bones.Count);
                for (var i = 0; i < sk.Bones.Count; i++)
                {
                    Equal(sk.Bones[i], ask.Bones[i]);
                }
                break;
            case ForcePlateDescription fp:
                var afp = Assert.IsType<ForcePlateDescription>(a);
                Assert.Equal(fp with { CalibrationMatrix = [], Corners = [], ChannelNames = [] }, afp with { CalibrationMatrix = [], Corners = [], ChannelNames = [] });
                Assert.Equal(fp.CalibrationMatrix, afp.CalibrationMatrix);
                Assert.Equal(fp.Corners, afp.Corners);
                Assert.Equal(fp.ChannelNames, afp.ChannelNames);
                break;
            case DeviceDescription dev:
                var adev = Assert.IsType<DeviceDescription>(a);
                Assert.Equal(dev with { ChannelNames = [] }, adev with { ChannelNames = [] });
                Assert.Equal(dev.ChannelNames, adev.ChannelNames);
                break;
            case CameraDescription cam:
                Assert.Equal(cam, Assert.IsType<CameraDescription>(a));
                break;
            case AssetDescription asset:
                var aa = Assert.IsType<AssetDescription>(a);
                Assert.Equal(asset.Name, aa.Name);
                Assert.Equal(asset.AssetType, aa.AssetType);
                Assert.Equal(asset.Id, aa.Id);
                Assert.Equal(asset.Markers, aa.Markers);
                Assert.Equal(asset.RigidBodies.Count, aa.RigidBodies.Count);
                for (var i = 0; i < asset.RigidBodies.Count; i++)
                {
                    Equal(asset.RigidBodies[i], aa.RigidBodies[i]);
                }
                break;
            case UnknownDescription u:
                var au = Assert.IsType<UnknownDescription>(a);
                Assert.Equal(u.TypeCode, au.TypeCode);
                Assert.Equal(u.Data.ToArray(), au.Data.ToArray());
                break;
            default:
                Assert.Fail($"unexpected description {e}");
                break;
        }
    }

    private static void Equal(RigidBodyDescription e, RigidBodyDescription a)
    {
        Assert.Equal(e.Name, a.Name);
        Assert.Equal(e.Id, a.Id);
        Assert.Equal(e.ParentId, a.ParentId);
        Assert.Equal(e.Offset, a.Offset);
        Assert.Equal(e.RotationOffset, a.RotationOffset);
        Assert.Equal(e.Markers, a.Markers);
    }
}
