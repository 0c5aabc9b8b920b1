using System.Globalization;
using System.Net;
using System.Net.Sockets;

namespace MarkerRepair.Cli.Infrastructure;

/// <summary>Parsing of addresses, ports and versions on the command line (exit 2 on bad values).</summary>
internal static class NetOptions
{
    public static IPAddress? ParseAddress(string? text, string option)
    {
        if (string.IsNullOrWhiteSpace(text))
        {
            return null;
        }
        return IPAddress.TryParse(text, out var ip) ? ip : throw new UsageException($"{option}: '{text}' is not an IP address");
    }

    /// <summary>An IP address or a host name resolved to its first IPv4 address.</summary>
    public static IPAddress Resolve(string text, string option)
    {
        if (IPAddress.TryParse(text, out var ip))
        {
            return ip;
        }
        try
        {
            foreach (var a in Dns.GetHostAddresses(text))
            {
                if (a.AddressFamily == AddressFamily.InterNetwork)
                {
                    return a;
                }
            }
        }
        catch (SocketException e)
        {
            throw new UsageException($"{option}: cannot resolve '{text}': {e.Message}", e);
        }
        throw new UsageException($"{option}: '{text}' has no IPv4 address");
    }

    public static IPAddress? ParseMulticast(string? text, string option)
    {
        var ip = ParseAddress(text, option);
        if (ip is null)
        {
            return null;
        }
        var b = ip.GetAddressBytes();
        if (ip.AddressFamily != AddressFamily.InterNetwork || b[0] < 224 || b[0] > 239)
        {
            throw new UsageException($"{option}: '{text}' is not an IPv4 multicast group (224.0.0.0 to 239.255.255.255)");
        }
        return ip;
    }

    public static int Port(int value, string option) =>
        value is >= 0 and <= 65535 ? value : throw new UsageException(string.Create(CultureInfo.InvariantCulture, $"{option}: {value} is not a port (0 to 65535)"));
}
