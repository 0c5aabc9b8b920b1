using System.Numerics;
using MarkerRepair.NatNet.Protocol;

namespace NatNetML;

/// <summary>Fills a reused <see cref="FrameOfMocapData"/> from a decoded <see cref="FrameOfData"/>; allocates only when a
/// frame is larger than any before it. Also deep-copies frames for <see cref="NatNetClientML.GetLastFrameOfData"/>.</summary>
internal static class FrameConverter
{
    public static void Fill(FrameOfData source, FrameOfMocapData target)
    {
        target.iFrame = source.FrameNumber;
        target.fTimestamp = source.Timestamp;
        target.Timecode = unchecked((int)source.Timecode);
        target.TimecodeSubframe = unchecked((int)source.TimecodeSubframe);
        target.CameraMidExposureTimestamp = unchecked((ulong)source.CameraMidExposureTimestamp);
        target.CameraDataReceivedTimestamp = unchecked((ulong)source.CameraDataReceivedTimestamp);
        target.TransmitTimestamp = unchecked((ulong)source.TransmitTimestamp);
        target.bRecording = (source.Params & FrameParams.Recording) != 0;
        target.bTrackingModelsChanged = (source.Params & FrameParams.TrackedModelsChanged) != 0;

        var sets = source.MarkerSets.AsSpan();
        target.MarkerSets = Ensure(target.MarkerSets, sets.Length);
        target.nMarkerSets = sets.Length;
        for (var i = 0; i < sets.Length; i++)
        {
            var set = target.MarkerSets[i];
            set.MarkerSetName = sets[i].Name;
            var points = source.MarkerSetMarkers.AsSpan(sets[i].FirstMarker, sets[i].MarkerCount);
            set.Markers = Ensure(set.Markers, points.Length);
            set.nMarkers = points.Length;
            for (var k = 0; k < points.Length; k++)
            {
                SetPoint(set.Markers[k], k, points[k]);
            }
        }

        var others = source.OtherMarkers.AsSpan();
        target.OtherMarkers = Ensure(target.OtherMarkers, others.Length);
        target.nOtherMarkers = others.Length;
        for (var i = 0; i < others.Length; i++)
        {
            SetPoint(target.OtherMarkers[i], i, others[i]);
        }

        var bodies = source.RigidBodies.AsSpan();
        target.RigidBodies = Ensure(target.RigidBodies, bodies.Length);
        target.nRigidBodies = bodies.Length;
        for (var i = 0; i < bodies.Length; i++)
        {
            SetBody(target.RigidBodies[i], bodies[i]);
        }

        var skeletons = source.Skeletons.AsSpan();
        target.Skeletons = Ensure(target.Skeletons, skeletons.Length);
        target.nSkeletons = skeletons.Length;
        for (var i = 0; i < skeletons.Length; i++)
        {
            var skeleton = target.Skeletons[i];
            skeleton.ID = skeletons[i].Id;
            var bones = source.SkeletonBones.AsSpan(skeletons[i].FirstBone, skeletons[i].BoneCount);
            skeleton.RigidBodies = Ensure(skeleton.RigidBodies, bones.Length);
            skeleton.nRigidBodies = bones.Length;
            for (var k = 0; k < bones.Length; k++)
            {
                SetBody(skeleton.RigidBodies[k], bones[k]);
            }
        }

        var labeled = source.LabeledMarkers.AsSpan();
        target.LabeledMarkers = Ensure(target.LabeledMarkers, labeled.Length);
        target.nMarkers = labeled.Length;
        for (var i = 0; i < labeled.Length; i++)
        {
            var m = target.LabeledMarkers[i];
            ref readonly var l = ref labeled[i];
            m.ID = l.Id;
            m.x = l.Position.X;
            m.y = l.Position.Y;
            m.z = l.Position.Z;
            m.size = l.Size;
            m.residual = l.Residual;
            m.parameters = (short)l.Params;
        }

        target.nForcePlates = FillAnalog(source.ForcePlates, target.ForcePlates, out var plates);
        target.ForcePlates = plates;
        target.nDevices = FillAnalog(source.Devices, target.Devices, out var devices);
        target.Devices = devices;
    }

    /// <summary>A deep copy of the used part of <paramref name="source"/> (allocates).</summary>
    public static FrameOfMocapData Copy(FrameOfMocapData source)
    {
        var copy = new FrameOfMocapData
        {
            iFrame = source.iFrame,
            fTimestamp = source.fTimestamp,
            Timecode = source.Timecode,
            TimecodeSubframe = source.TimecodeSubframe,
            CameraMidExposureTimestamp = source.CameraMidExposureTimestamp,
            CameraDataReceivedTimestamp = source.CameraDataReceivedTimestamp,
            TransmitTimestamp = source.TransmitTimestamp,
            bRecording = source.bRecording,
            bTrackingModelsChanged = source.bTrackingModelsChanged,
            nMarkerSets = source.nMarkerSets,
            MarkerSets = new MarkerSetData[source.nMarkerSets],
            nOtherMarkers = source.nOtherMarkers,
            OtherMarkers = CopyMarkers(source.OtherMarkers, source.nOtherMarkers),
            nRigidBodies = source.nRigidBodies,
            RigidBodies = CopyBodies(source.RigidBodies, source.nRigidBodies),
            nSkeletons = source.nSkeletons,
            Skeletons = new SkeletonData[source.nSkeletons],
            nMarkers = source.nMarkers,
            LabeledMarkers = CopyMarkers(source.LabeledMarkers, source.nMarkers),
            nForcePlates = source.nForcePlates,
            ForcePlates = new ForcePlateData[source.nForcePlates],
            nDevices = source.nDevices,
            Devices = new DeviceData[source.nDevices],
        };
        for (var i = 0; i < source.nMarkerSets; i++)
        {
            var s = source.MarkerSets[i];
            copy.MarkerSets[i] = new MarkerSetData { MarkerSetName = s.MarkerSetName, nMarkers = s.nMarkers, Markers = CopyMarkers(s.Markers, s.nMarkers) };
        }
        for (var i = 0; i < source.nSkeletons; i++)
        {
            var s = source.Skeletons[i];
            copy.Skeletons[i] = new SkeletonData { ID = s.ID, nRigidBodies = s.nRigidBodies, RigidBodies = CopyBodies(s.RigidBodies, s.nRigidBodies) };
        }
        for (var i = 0; i < source.nForcePlates; i++)
        {
            var p = source.ForcePlates[i];
            copy.ForcePlates[i] = new ForcePlateData { ID = p.ID, nChannels = p.nChannels, ChannelData = CopyChannels(p.ChannelData, p.nChannels) };
        }
        for (var i = 0; i < source.nDevices; i++)
        {
            var d = source.Devices[i];
            copy.Devices[i] = new DeviceData { ID = d.ID, nChannels = d.nChannels, ChannelData = CopyChannels(d.ChannelData, d.nChannels) };
        }
        return copy;
    }

    private static int FillAnalog<T>(AnalogSection section, T[] existing, out T[] result)
        where T : class, new()
    {
        var entries = section.Entries.AsSpan();
        result = Ensure(existing, entries.Length);
        for (var i = 0; i < entries.Length; i++)
        {
            var channels = section.GetChannels(i);
            AnalogChannelData[] data;
            switch (result[i])
            {
                case ForcePlateData plate:
                    plate.ID = entries[i].Id;
                    plate.nChannels = channels.Length;
                    plate.ChannelData = data = Ensure(plate.ChannelData, channels.Length);
                    break;
                case DeviceData device:
                    device.ID = entries[i].Id;
                    device.nChannels = channels.Length;
                    device.ChannelData = data = Ensure(device.ChannelData, channels.Length);
                    break;
                default:
                    continue;
            }
            for (var c = 0; c < channels.Length; c++)
            {
                var samples = section.Samples.AsSpan(channels[c].FirstSample, channels[c].SampleCount);
                var channel = data[c];
                if (channel.Values.Length < samples.Length)
                {
                    channel.Values = new float[Math.Max(samples.Length, channel.Values.Length * 2)];
                }
                samples.CopyTo(channel.Values);
                channel.nFrames = samples.Length;
            }
        }
        return entries.Length;
    }

    private static void SetPoint(Marker m, int index, Vector3 p)
    {
        m.ID = index;
        m.x = p.X;
        m.y = p.Y;
        m.z = p.Z;
        m.size = 0;
        m.residual = 0;
        m.parameters = 0;
    }

    private static void SetBody(RigidBodyData target, in MarkerRepair.NatNet.Protocol.RigidBodyData source)
    {
        target.ID = source.Id;
        target.x = source.Position.X;
        target.y = source.Position.Y;
        target.z = source.Position.Z;
        target.qx = source.Orientation.X;
        target.qy = source.Orientation.Y;
        target.qz = source.Orientation.Z;
        target.qw = source.Orientation.W;
        target.MeanError = source.MeanError;
        target.Tracked = source.TrackingValid;
    }

    private static T[] Ensure<T>(T[] array, int count)
        where T : class, new()
    {
        if (array.Length >= count)
        {
            return array;
        }
        var grown = new T[Math.Max(count, array.Length * 2)];
        Array.Copy(array, grown, array.Length);
        for (var i = array.Length; i < grown.Length; i++)
        {
            grown[i] = new T();
        }
        return grown;
    }

    private static Marker[] CopyMarkers(Marker[] source, int count)
    {
        var copy = new Marker[count];
        for (var i = 0; i < count; i++)
        {
            copy[i] = new Marker();
            copy[i].CopyFrom(source[i]);
        }
        return copy;
    }

    private static RigidBodyData[] CopyBodies(RigidBodyData[] source, int count)
    {
        var copy = new RigidBodyData[count];
        for (var i = 0; i < count; i++)
        {
            copy[i] = new RigidBodyData();
            copy[i].CopyFrom(source[i]);
        }
        return copy;
    }

    private static AnalogChannelData[] CopyChannels(AnalogChannelData[] source, int count)
    {
        var copy = new AnalogChannelData[count];
        for (var i = 0; i < count; i++)
        {
            copy[i] = new AnalogChannelData { nFrames = source[i].nFrames, Values = source[i].Values.AsSpan(0, source[i].nFrames).ToArray() };
        }
        return copy;
    }
}
