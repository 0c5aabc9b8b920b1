using System.Globalization;
using MarkerRepair.NatNet.Protocol;
using MarkerRepair.NatNet.Transport.Server;

namespace MarkerRepair.NatNet.Transport.Recording;

/// <summary>
/// Replays a raw recording (<c>live --record</c>) through a <see cref="NatNetServer"/>, bit for bit and at
/// the recorded timing (times <c>speed</c>): SERVERINFO sets the server's NatNet version, MODELDEF packets
/// are served verbatim to model requests, FRAMEOFDATA packets are sent unchanged to every client and the
/// multicast group; other packets are skipped. Runs on the caller's thread (use <see cref="PlayAsync"/> for
/// a background one).
/// </summary>
public sealed class RawRecordingPlayer
{
    private readonly string _path;
    private readonly TimeProvider _time;

    /// <summary>Prepares to play <paramref name="path"/>.</summary>
    public RawRecordingPlayer(string path, TimeProvider? time = null)
    {
        ArgumentNullException.ThrowIfNull(path);
        _path = path;
        _time = time ?? TimeProvider.System;
    }

    /// <summary>Frames sent by the last play.</summary>
    public long FramesSent { get; private set; }

    /// <summary>Plays the file once (or until cancelled) on a thread-pool thread.</summary>
    public Task PlayAsync(NatNetServer server, double speed = 1.0, bool loop = false, CancellationToken cancellationToken = default) =>
        Task.Factory.StartNew(() => Play(server, speed, loop, cancellationToken), cancellationToken, TaskCreationOptions.LongRunning, TaskScheduler.Default);

    /// <summary>Plays the file through <paramref name="server"/>; returns when it ends (or is cancelled).
    /// Throws <see cref="InvalidDataException"/> naming the file and byte offset for a damaged file.</summary>
    public void Play(NatNetServer server, double speed = 1.0, bool loop = false, CancellationToken cancellationToken = default)
    {
        ArgumentNullException.ThrowIfNull(server);
        if (!(speed > 0) || !double.IsFinite(speed))
        {
            throw new ArgumentOutOfRangeException(nameof(speed), speed, "speed must be a positive number");
        }
        FramesSent = 0;
        do
        {
            using var reader = new RawRecordingReader(_path);
            var start = _time.GetTimestamp();
            long? firstTicks = null;
            while (!cancellationToken.IsCancellationRequested && reader.TryReadNext(out var record))
            {
                var packet = record.Packet.Span;
                var id = NatNetPacket.Identify(packet);
                if (id is not (NatNetMessageId.FrameOfData or NatNetMessageId.ModelDef or NatNetMessageId.ServerInfo))
                {
                    continue;
                }
                firstTicks ??= record.Ticks;
                var offsetSeconds = (record.Ticks - firstTicks.Value) / (double)reader.TickFrequency / speed;
                var due = start + (long)(offsetSeconds * _time.TimestampFrequency);
                var remaining = due - _time.GetTimestamp();
                if (remaining > 0)
                {
                    var delay = TimeSpan.FromSeconds((double)remaining / _time.TimestampFrequency);
                    if (cancellationToken.WaitHandle.WaitOne(delay))
                    {
                        break;
                    }
                }
                switch (id)
                {
                    case NatNetMessageId.ServerInfo:
                        if (NatNetPacket.TryRead(packet, out var p).IsSuccess && ServerInfoMessage.TryRead(p.Payload, default, out var info, out _).IsSuccess
                            && info.Sender.NatNetVersion.IsSupported)
                        {
                            server.Version = info.Sender.NatNetVersion;
                        }
                        break;
                    case NatNetMessageId.ModelDef:
                        server.SetModelDefinitionsPacket(packet);
                        break;
                    default:
                        if (server.SendFramePacket(packet))
                        {
                            FramesSent++;
                        }
                        break;
                }
            }
            if (reader.TruncatedTail)
            {
                server.Options.Log?.Invoke(NatNetLogLevel.Warning, string.Create(CultureInfo.InvariantCulture, $"{_path}: the last record is cut short (the recording was interrupted); replay stops there"));
            }
        }
        while (loop && !cancellationToken.IsCancellationRequested);
    }
}
