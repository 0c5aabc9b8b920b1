using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace MarkerRepair.NatNet.Tests.Protocol;

/// <summary>Model definitions with every description type a version carries.</summary>
internal static class SampleModelDefs
{
    private static RigidBodyDescription Body(string name, int id, int parent, NatNetVersion v, int markers)
    {
        var list = new List<RigidBodyMarkerDescription>();
        if (v.IsAtLeast(3, 0))
        {
            for (var i = 0; i < markers; i++)
            {
                list.Add(new RigidBodyMarkerDescription(new Vector3(0.125f * i, -0.25f, 0.5f), i + 1, v.IsAtLeast(4, 0) ? $"{name}_{i + 1}" : string.Empty));
            }
        }
        return new RigidBodyDescription(name, id, parent, new Vector3(0.5f, 0.25f * id, -0.125f), list)
        {
            RotationOffset = v.IsAtLeast(4, 2) ? Quaternion.Normalize(new Quaternion(0.25f, 0.5f, 0, 1)) : Quaternion.Identity,
        };
    }

    public static ModelDefinitionsMessage Rich(NatNetVersion v)
    {
        var list = new List<DataDescription>
        {
            new MarkerSetDescription("Derrick", ["Derrick:LASI", "Derrick:RASI", "Derrick:LPSI"]),
            new MarkerSetDescription("all", ["Derrick:LASI", "Derrick:RASI", "Derrick:LPSI", "Unlabeled 1036"]),
            new MarkerSetDescription("empty", []),
            Body("RaceQuad", 2, -1, v, 5),
            Body("Wand", 3, -1, v, 0),
        };
        if (v.IsAtLeast(2, 1))
        {
            list.Add(new SkeletonDescription("Derrick", 7, [Body("Hip", 1, 0, v, 3), Body("Ab", 2, 1, v, 0), Body("Chest", 3, 2, v, 2)]));
        }
        if (v.IsAtLeast(2, 9))
        {
            var cal = new float[144];
            for (var i = 0; i < cal.Length; i++)
            {
                cal[i] = i % 13 == 0 ? 1 : 0.5f * (i % 7);
            }
            list.Add(new ForcePlateDescription(1, "FP-0001", 0.6f, 0.4f, new Vector3(0, -0.03f, 0), cal,
                [new(0, 0, 0), new(0.6f, 0, 0), new(0.6f, 0, 0.4f), new(0, 0, 0.4f)], 2, 1, ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]));
        }
        if (v.IsAtLeast(2, 11))
        {
            list.Add(new DeviceDescription(9, "NI-DAQ", "SN42", 1, 2, ["EMG1", "EMG2"]));
        }
        if (v.IsAtLeast(3, 0))
        {
            list.Add(new CameraDescription("Prime 41 #1", new Vector3(2, 3, -4), Quaternion.Normalize(new Quaternion(0.1f, 0.2f, 0.3f, 0.9f))));
        }
        if (v.IsAtLeast(4, 1))
        {
            list.Add(new AssetDescription("Trolley", 1, 20, [Body("Frame", 1, -1, v, 2)],
                [new AssetMarkerDescription("Trolley_1", 1, new Vector3(1, 2, 3), 0.015f, 8), new AssetMarkerDescription("Trolley_2", 2, new Vector3(-1, 2, 3), 0.014f, 0)]));
            list.Add(new UnknownDescription(42, new byte[] { 1, 2, 3, 4, 5 }));
        }
        return new ModelDefinitionsMessage(list);
    }
}
