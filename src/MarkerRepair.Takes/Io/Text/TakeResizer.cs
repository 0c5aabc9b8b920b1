using MarkerRepair.Core.Takes;

namespace MarkerRepair.Takes.Io.Text;

/// <summary>
/// Copies a take into one with another frame count (text readers allocate a take for the expected
/// number of rows and grow or trim it only when the file disagrees).
/// </summary>
internal static class TakeResizer
{
    /// <summary>A take like <paramref name="take"/> with <paramref name="frameCount"/> frames: the first
    /// frames copied, any new frames missing. Shares nothing mutable with the original.</summary>
    public static Take Resize(Take take, int frameCount)
    {
        var copy = new Take(take.FrameRateHz, take.FirstFrame, take.MarkerNames, frameCount)
        {
            SourceUnit = take.SourceUnit,
            UpAxis = take.UpAxis,
            SourceFormat = take.SourceFormat,
            SourceDocument = take.SourceDocument,
        };
        var frames = Math.Min(frameCount, take.FrameCount);
        Array.Copy(take.MarkerIds, copy.MarkerIds, take.MarkerIds.Length);
        Array.Copy(take.Positions, copy.Positions, (long)frames * take.MarkerCount);
        if (take.Residuals is not null)
        {
            Array.Copy(take.Residuals, copy.EnsureResiduals(), (long)frames * take.MarkerCount);
        }
        if (take.Provenance is not null)
        {
            var provenance = copy.EnsureProvenance();
            Array.Copy(take.Provenance, provenance, (long)frames * take.MarkerCount);
        }
        copy.Metadata.AddRange(take.Metadata);
        foreach (var body in take.RigidBodies)
        {
            var b = new RigidBodyTrack(body.Name, body.Id, body.Kind, frameCount) { Parent = body.Parent, HasMeanError = body.HasMeanError };
            body.Positions.CopyTo(b.Positions, frames);
            body.Rotations.CopyTo(b.Rotations, frames);
            body.MeanErrorMetres.CopyTo(b.MeanErrorMetres, frames);
            foreach (var marker in body.Markers)
            {
                var m = new AttachedMarkerTrack(marker.Name, marker.Id, frameCount) { HasQuality = marker.HasQuality };
                Array.Copy(marker.Positions, m.Positions, frames);
                Array.Copy(marker.Quality, m.Quality, frames);
                b.Markers.Add(m);
            }
            copy.RigidBodies.Add(b);
        }
        return copy;
    }
}
