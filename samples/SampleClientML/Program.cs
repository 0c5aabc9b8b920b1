// A NatNetML console client in the style of the NatNet SDK's SampleClientML, written against the
// MarkerRepair NatNetML shim. Usage:
//   SampleClientML [serverAddress] [localAddress] [unicast|multicast] [frames] [commandPort]
// Defaults: 127.0.0.1, any local address, unicast, 0 frames (run until Ctrl-C), port 1510.
using System.Globalization;
using NatNetML;

namespace SampleClientML;

internal static class Program
{
    private static readonly CultureInfo Inv = CultureInfo.InvariantCulture;
    private static int _framesToPrint;
    private static int _framesPrinted;
    private static readonly ManualResetEventSlim Done = new(false);

    private static int Main(string[] args)
    {
        var server = args.Length > 0 ? args[0] : "127.0.0.1";
        var local = args.Length > 1 ? args[1] : string.Empty;
        var type = args.Length > 2 && args[2].Equals("multicast", StringComparison.OrdinalIgnoreCase) ? ConnectionType.Multicast : ConnectionType.Unicast;
        _framesToPrint = args.Length > 3 ? int.Parse(args[3], Inv) : 0;
        var commandPort = args.Length > 4 ? ushort.Parse(args[4], Inv) : (ushort)1510;

        Console.WriteLine("SampleClientML managed client application starting...");
        using var client = new NatNetClientML();
        var version = client.NatNetVersion();
        Console.WriteLine(string.Format(Inv, "NatNet version: {0}.{1}.{2}.{3}", version[0], version[1], version[2], version[3]));

        var connectParams = new NatNetClientML.ConnectParams
        {
            ConnectionType = type,
            ServerAddress = server,
            LocalAddress = local,
            ServerCommandPort = commandPort,
        };
        Console.WriteLine(string.Format(Inv, "Connecting to {0}:{1} ({2})...", server, commandPort, type));
        var rc = client.Connect(connectParams);
        if (rc != 0)
        {
            Console.WriteLine(string.Format(Inv, "Error connecting to the server: code {0}", rc));
            return 1;
        }

        var description = new ServerDescription();
        client.GetServerDescription(description);
        Console.WriteLine("Server application info:");
        Console.WriteLine(string.Format(Inv, "Application: {0} (ver. {1})", description.HostApp, string.Join('.', description.HostAppVersion)));
        Console.WriteLine(string.Format(Inv, "NatNet Version: {0}", string.Join('.', description.NatNetVersion)));
        Console.WriteLine(string.Format(Inv, "Server IP: {0}", description.HostComputerName));
        if (description.bConnectionInfoValid)
        {
            Console.WriteLine(string.Format(Inv, "Clock frequency: {0} Hz, data port {1}, multicast {2}", description.HighResClockFrequency, description.ConnectionDataPort, description.ConnectionMulticast));
        }
        if (client.SendMessageAndWait("FrameRate", out var response, out var size) == 0 && size == 4)
        {
            Console.WriteLine(string.Format(Inv, "Mocap Framerate : {0:0.00}", BitConverter.ToSingle(response, 0)));
        }

        PrintDataDescriptions(client);

        Console.CancelKeyPress += (_, e) =>
        {
            e.Cancel = true;
            Done.Set();
        };
        client.OnFrameReady += OnFrameReady;
        Done.Wait();
        client.OnFrameReady -= OnFrameReady;
        client.Disconnect();
        Console.WriteLine(string.Format(Inv, "Received {0} frames. Disconnected.", _framesPrinted));
        return 0;
    }

    private static void PrintDataDescriptions(NatNetClientML client)
    {
        if (!client.GetDataDescriptions(out var descriptions))
        {
            Console.WriteLine("No data descriptions.");
            return;
        }
        Console.WriteLine(string.Format(Inv, "Data Descriptions [Count={0}]", descriptions.Count));
        foreach (var d in descriptions)
        {
            switch (d.type)
            {
                case (int)DataDescriptorType.eMarkerSetData:
                    var ms = (MarkerSet)d;
                    Console.WriteLine(string.Format(Inv, "MarkerSet: {0} [{1} markers]", ms.Name, ms.nMarkers));
                    for (var i = 0; i < ms.nMarkers; i++)
                    {
                        Console.WriteLine("\t" + ms.MarkerNames[i]);
                    }
                    break;
                case (int)DataDescriptorType.eRigidbodyData:
                    var rb = (RigidBody)d;
                    Console.WriteLine(string.Format(Inv, "RigidBody: {0} [ID={1} Parent={2} Markers={3}]", rb.Name, rb.ID, rb.parentID, rb.nMarkers));
                    break;
                case (int)DataDescriptorType.eSkeletonData:
                    var sk = (Skeleton)d;
                    Console.WriteLine(string.Format(Inv, "Skeleton: {0} [ID={1} Bones={2}]", sk.Name, sk.ID, sk.nRigidBodies));
                    break;
                case (int)DataDescriptorType.eForcePlateData:
                    var fp = (ForcePlate)d;
                    Console.WriteLine(string.Format(Inv, "ForcePlate: {0} [ID={1} Channels={2}]", fp.Serial, fp.ID, fp.ChannelCount));
                    break;
                case (int)DataDescriptorType.eDeviceData:
                    var dev = (Device)d;
                    Console.WriteLine(string.Format(Inv, "Device: {0} [ID={1} Channels={2}]", dev.Name, dev.ID, dev.ChannelCount));
                    break;
                case (int)DataDescriptorType.eCameraData:
                    var cam = (Camera)d;
                    Console.WriteLine(string.Format(Inv, "Camera: {0} [{1:0.00}, {2:0.00}, {3:0.00}]", cam.Name, cam.x, cam.y, cam.z));
                    break;
            }
        }
    }

    private static void OnFrameReady(FrameOfMocapData data, NatNetClientML client)
    {
        var w = Console.Out;
        w.WriteLine(string.Format(Inv, "FrameID : {0}", data.iFrame));
        w.WriteLine(string.Format(Inv, "Timestamp : {0:0.000}", data.fTimestamp));
        var latency = client.SecondsSinceHostTimestamp(data.CameraMidExposureTimestamp);
        if (!double.IsNaN(latency))
        {
            w.WriteLine(string.Format(Inv, "Latency (capture to client) : {0:0.00} milliseconds", latency * 1000));
        }
        w.WriteLine(string.Format(Inv, "Rigid Bodies [Count={0}]", data.nRigidBodies));
        for (var i = 0; i < data.nRigidBodies; i++)
        {
            var rb = data.RigidBodies[i];
            w.WriteLine(string.Format(Inv, "Rigid Body [ID={0}  Error={1:0.000}  Valid={2}]", rb.ID, rb.MeanError, rb.Tracked ? 1 : 0));
            w.WriteLine(string.Format(Inv, "\tx\ty\tz\tqx\tqy\tqz\tqw"));
            w.WriteLine(string.Format(Inv, "\t{0:0.000}\t{1:0.000}\t{2:0.000}\t{3:0.000}\t{4:0.000}\t{5:0.000}\t{6:0.000}", rb.x, rb.y, rb.z, rb.qx, rb.qy, rb.qz, rb.qw));
        }
        w.WriteLine(string.Format(Inv, "Labeled Markers [Count={0}]", data.nMarkers));
        for (var i = 0; i < data.nMarkers; i++)
        {
            var m = data.LabeledMarkers[i];
            var model = (int)((uint)m.ID >> 16);
            var marker = m.ID & 0xFFFF;
            var p = m.parameters;
            w.WriteLine(string.Format(Inv,
                "Labeled Marker [ModelID={0}, MarkerID={1}, Occluded={2}, PCSolved={3}, ModelSolved={4}] [size={5:0.000}] [residual={6:0.0000}] [pos={7:0.000},{8:0.000},{9:0.000}]",
                model, marker, (p & 0x01) != 0 ? 1 : 0, (p & 0x02) != 0 ? 1 : 0, (p & 0x04) != 0 ? 1 : 0, m.size, m.residual, m.x, m.y, m.z));
        }
        if (++_framesPrinted >= _framesToPrint && _framesToPrint > 0)
        {
            Done.Set();
        }
    }
}
