using System.Buffers.Binary;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// The parameter section: a 4-byte preamble (reserved, key 0x50, block count, processor type)
/// followed by group and parameter records. A record is: name length (negative = locked), group id
/// (negative = a group, positive = a parameter of that group), the name, a 16-bit offset from that
/// word to the next record (0 = last), then for a group a description, for a parameter its type,
/// dimension count, dimensions, data and description. Reading checks every size against the record,
/// the section and the file before it reads.
/// </summary>
internal sealed class C3dParameterSection
{
    /// <summary>The largest dimension count accepted (the C3D specification allows 7).</summary>
    public const int MaxDimensions = 7;

    private const int PreambleSize = 4;
    private const int MaxRecordContent = short.MaxValue - 2;

    public C3dParameterSection(IReadOnlyList<C3dGroup> groups, IReadOnlyList<C3dParameter> parameters)
    {
        Groups = groups;
        Parameters = parameters;
    }

    /// <summary>Groups in file order.</summary>
    public IReadOnlyList<C3dGroup> Groups { get; }

    /// <summary>Parameters in file order.</summary>
    public IReadOnlyList<C3dParameter> Parameters { get; }

    /// <summary>The group with this name (case-insensitive), or null.</summary>
    public C3dGroup? FindGroup(string name)
    {
        foreach (var g in Groups)
        {
            if (string.Equals(g.Name, name, StringComparison.OrdinalIgnoreCase))
            {
                return g;
            }
        }
        return null;
    }

    /// <summary>The name of group <paramref name="id"/>, or "GROUP{id}" when the file never defined it.</summary>
    public string GroupName(int id)
    {
        foreach (var g in Groups)
        {
            if (g.Id == id)
            {
                return g.Name;
            }
        }
        return FormattableString.Invariant($"GROUP{id}");
    }

    /// <summary>The first parameter <c>GROUP:NAME</c> (case-insensitive), or null.</summary>
    public C3dParameter? Find(string group, string name)
    {
        var g = FindGroup(group);
        if (g is null)
        {
            return null;
        }
        foreach (var p in Parameters)
        {
            if (p.GroupId == g.Id && string.Equals(p.Name, name, StringComparison.OrdinalIgnoreCase))
            {
                return p;
            }
        }
        return null;
    }

    /// <summary>Reads the records from <paramref name="start"/> (the preamble) up to <paramref name="limit"/> (exclusive).</summary>
    public static C3dParameterSection Read(C3dSource source, long start, long limit, C3dNumberFormat format)
    {
        var groups = new List<C3dGroup>();
        var parameters = new List<C3dParameter>();
        var p = start + PreambleSize;
        while (p + 2 <= limit)
        {
            var head = source.Slice(p, 2, "a parameter record");
            var nameLength = (sbyte)head[0];
            var groupId = (sbyte)head[1];
            if (nameLength == 0 || groupId == 0)
            {
                break;
            }
            var n = Math.Abs((int)nameLength);
            var offsetAt = p + 2 + n;
            if (offsetAt + 2 > limit)
            {
                throw source.At(p, FormattableString.Invariant(
                    $"parameter record with a {n}-character name runs past the end of the parameter section at byte {limit}"));
            }
            var name = C3dText.Decode(source.Slice(p + 2, n, "a parameter name"));
            var offset = format.ReadInt16(source.Slice(offsetAt, 2, "a parameter record offset"));
            var last = offset == 0;
            var next = last ? limit : offsetAt + offset;
            if (!last && (offset < 2 || next > limit))
            {
                throw source.At(offsetAt, FormattableString.Invariant(
                    $"record '{name}' says the next record starts {offset} bytes on, at byte {next}, outside the parameter section (bytes {start}..{limit - 1})"));
            }
            var contentStart = offsetAt + 2;
            var content = source.Slice(contentStart, next - contentStart, "a parameter record");
            if (groupId < 0)
            {
                groups.Add(ReadGroup(-groupId, name, nameLength < 0, content));
            }
            else
            {
                var groupName = GroupNameSoFar(groups, groupId);
                parameters.Add(ReadParameter(source, contentStart, groupId, groupName, name, nameLength < 0, content, format));
            }
            if (last)
            {
                break;
            }
            p = next;
        }
        return new C3dParameterSection(groups, parameters);
    }

    /// <summary>Serialises groups and parameters in Intel encoding, preamble included, padded to whole
    /// 512-byte blocks; throws when a record or the section cannot be represented.</summary>
    public static byte[] WriteIntel(IReadOnlyList<C3dGroup> groups, IReadOnlyList<C3dParameter> parameters, out int blocks)
    {
        var records = new List<byte[]>(groups.Count + parameters.Count);
        var total = PreambleSize + 2; // room for the terminating zero record
        foreach (var g in groups)
        {
            var r = GroupRecord(g);
            records.Add(r);
            total += r.Length;
        }
        foreach (var p in parameters)
        {
            var r = ParameterRecord(p);
            records.Add(r);
            total += r.Length;
        }
        blocks = (total + C3dHeader.Size - 1) / C3dHeader.Size;
        if (blocks > byte.MaxValue)
        {
            throw new InvalidOperationException(FormattableString.Invariant(
                $"the parameters need {blocks} blocks of 512 bytes; a C3D parameter section holds at most 255"));
        }
        var section = new byte[blocks * C3dHeader.Size];
        section[0] = 1;
        section[1] = C3dHeader.Key;
        section[2] = (byte)blocks;
        section[3] = (byte)C3dProcessorType.Intel;
        var at = PreambleSize;
        foreach (var r in records)
        {
            r.CopyTo(section, at);
            at += r.Length;
        }
        return section;
    }

    private static string GroupNameSoFar(List<C3dGroup> groups, int id)
    {
        foreach (var g in groups)
        {
            if (g.Id == id)
            {
                return g.Name;
            }
        }
        return FormattableString.Invariant($"GROUP{id}");
    }

    private static C3dGroup ReadGroup(int id, string name, bool locked, ReadOnlySpan<byte> content)
    {
        var description = string.Empty;
        if (content.Length >= 1)
        {
            // A description that claims more bytes than its record holds is cut to the record.
            var length = Math.Min(content[0], content.Length - 1);
            description = C3dText.Decode(content.Slice(1, length));
        }
        return new C3dGroup(id, name, description, locked);
    }

    private static C3dParameter ReadParameter(
        C3dSource source, long contentStart, int groupId, string groupName, string name, bool locked, ReadOnlySpan<byte> content, C3dNumberFormat format)
    {
        if (content.Length < 2)
        {
            throw source.AtParameter(groupName, name, FormattableString.Invariant(
                $"record at byte {contentStart} is {content.Length} bytes long, too short for a type and a dimension count"));
        }
        var type = (sbyte)content[0];
        if (type is not (-1 or 1 or 2 or 4))
        {
            throw source.AtParameter(groupName, name, FormattableString.Invariant(
                $"unknown data type {type} at byte {contentStart} (expected -1, 1, 2 or 4)"));
        }
        var dimensionCount = (int)content[1];
        if (dimensionCount > MaxDimensions)
        {
            throw source.AtParameter(groupName, name, FormattableString.Invariant(
                $"{dimensionCount} dimensions at byte {contentStart + 1} (at most {MaxDimensions})"));
        }
        if (2 + dimensionCount > content.Length)
        {
            throw source.AtParameter(groupName, name, FormattableString.Invariant(
                $"{dimensionCount} dimensions run past the end of the record at byte {contentStart + content.Length}"));
        }
        var dimensions = content.Slice(2, dimensionCount);
        long elements = 1;
        foreach (var d in dimensions)
        {
            elements *= d;
        }
        var size = elements * Math.Abs((int)type);
        var dataStart = 2 + dimensionCount;
        if (size > content.Length - dataStart)
        {
            throw source.AtParameter(groupName, name, FormattableString.Invariant(
                $"dimensions [{string.Join(',', dimensions.ToArray())}] need {size} data bytes from byte {contentStart + dataStart} but the record holds only {content.Length - dataStart}"));
        }
        var data = content.Slice(dataStart, (int)size).ToArray();
        format.ToIntel(data, (C3dParameterType)type);
        var description = string.Empty;
        var descriptionAt = dataStart + (int)size;
        if (descriptionAt < content.Length)
        {
            var length = Math.Min(content[descriptionAt], content.Length - descriptionAt - 1);
            description = C3dText.Decode(content.Slice(descriptionAt + 1, length));
        }
        return new C3dParameter(groupId, name, (C3dParameterType)type, dimensions, data, description, locked);
    }

    private static byte[] GroupRecord(C3dGroup group)
    {
        var name = Name(group.Name);
        var description = C3dText.Encode(group.Description, byte.MaxValue);
        var record = new byte[2 + name.Length + 2 + 1 + description.Length];
        record[0] = (byte)(sbyte)(group.Locked ? -name.Length : name.Length);
        record[1] = (byte)(sbyte)-group.Id;
        name.CopyTo(record, 2);
        var at = 2 + name.Length;
        BinaryPrimitives.WriteInt16LittleEndian(record.AsSpan(at), (short)(record.Length - at));
        record[at + 2] = (byte)description.Length;
        description.CopyTo(record, at + 3);
        return record;
    }

    private static byte[] ParameterRecord(C3dParameter parameter)
    {
        var name = Name(parameter.Name);
        var description = C3dText.Encode(parameter.Description, byte.MaxValue);
        var dims = parameter.Dimensions;
        var contentLength = 2 + dims.Length + parameter.Data.Length + 1 + description.Length;
        if (contentLength > MaxRecordContent)
        {
            throw new InvalidOperationException(FormattableString.Invariant(
                $"parameter {parameter.Name} holds {parameter.Data.Length} bytes, more than a C3D parameter record can"));
        }
        var record = new byte[2 + name.Length + 2 + contentLength];
        record[0] = (byte)(sbyte)(parameter.Locked ? -name.Length : name.Length);
        record[1] = (byte)(sbyte)parameter.GroupId;
        name.CopyTo(record, 2);
        var at = 2 + name.Length;
        BinaryPrimitives.WriteInt16LittleEndian(record.AsSpan(at), (short)(2 + contentLength));
        at += 2;
        record[at++] = (byte)(sbyte)parameter.Type;
        record[at++] = (byte)dims.Length;
        dims.CopyTo(record.AsSpan(at));
        at += dims.Length;
        parameter.Data.CopyTo(record.AsSpan(at));
        at += parameter.Data.Length;
        record[at++] = (byte)description.Length;
        description.CopyTo(record, at);
        return record;
    }

    private static byte[] Name(string name)
    {
        var bytes = C3dText.Encode(name, sbyte.MaxValue);
        return bytes.Length == 0 ? "_"u8.ToArray() : bytes;
    }
}
