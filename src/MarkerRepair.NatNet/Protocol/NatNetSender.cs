namespace MarkerRepair.NatNet.Protocol;

/// <summary>
/// The sender block of CONNECT, SERVERINFO and DISCOVERY: a 256-byte NUL-terminated application name,
/// the application's version and the NatNet version it speaks (4 bytes each, major first).
/// </summary>
/// <param name="AppName">Application name, at most 255 UTF-8 bytes (e.g. "Motive", "NatNetLib").</param>
/// <param name="AppVersion">The application's own version.</param>
/// <param name="NatNetVersion">The NatNet bitstream version the sender speaks.</param>
public readonly record struct NatNetSender(string AppName, NatNetVersion AppVersion, NatNetVersion NatNetVersion)
{
    internal const string NameField = "Sender.AppName";

    internal static NatNetSender Read(ref NatNetSpanReader reader)
    {
        var name = reader.ReadFixedCString(NatNetLimits.SenderNameBytes, NameField);
        var app = reader.ReadVersion("Sender.AppVersion");
        var natnet = reader.ReadVersion("Sender.NatNetVersion");
        return new NatNetSender(reader.Failed ? string.Empty : NatNetText.Decode(name), app, natnet);
    }

    internal void Write(ref NatNetSpanWriter writer)
    {
        writer.WriteFixedCString(AppName, NatNetLimits.SenderNameBytes, NameField);
        writer.WriteVersion(AppVersion, "Sender.AppVersion");
        writer.WriteVersion(NatNetVersion, "Sender.NatNetVersion");
    }
}
