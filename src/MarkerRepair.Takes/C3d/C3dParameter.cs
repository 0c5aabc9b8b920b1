using System.Buffers.Binary;

namespace MarkerRepair.Takes.C3d;

/// <summary>
/// One C3D parameter, kept raw so it can be written back unchanged: type, dimensions and data.
/// The data are held in Intel encoding whatever the source processor was. Immutable.
/// </summary>
internal sealed class C3dParameter
{
    /// <summary>Largest dimension value (dimensions are stored as bytes).</summary>
    public const int MaxDimension = 255;

    private readonly byte[] _dimensions;
    private readonly byte[] _data;

    public C3dParameter(int groupId, string name, C3dParameterType type, ReadOnlySpan<byte> dimensions, byte[] intelData, string description, bool locked)
    {
        GroupId = groupId;
        Name = name;
        Type = type;
        _dimensions = dimensions.ToArray();
        _data = intelData;
        Description = description;
        Locked = locked;
    }

    /// <summary>The group number this parameter belongs to.</summary>
    public int GroupId { get; }

    /// <summary>Parameter name, e.g. SCALE.</summary>
    public string Name { get; }

    /// <summary>Element type.</summary>
    public C3dParameterType Type { get; }

    /// <summary>Dimensions (empty for a scalar).</summary>
    public ReadOnlySpan<byte> Dimensions => _dimensions;

    /// <summary>The data in Intel encoding.</summary>
    public ReadOnlySpan<byte> Data => _data;

    /// <summary>Description text.</summary>
    public string Description { get; }

    /// <summary>True when the file marked the parameter locked.</summary>
    public bool Locked { get; }

    /// <summary>Bytes per element.</summary>
    public int ElementSize => Math.Abs((int)Type);

    /// <summary>Number of elements in the data.</summary>
    public int ElementCount => _data.Length / ElementSize;

    /// <summary>Element <paramref name="index"/> as a number (Byte, Int16 or Single); NaN for characters or out of range.
    /// Int16 values are read as signed.</summary>
    public double GetNumber(int index)
    {
        if (index < 0 || index >= ElementCount)
        {
            return double.NaN;
        }
        return Type switch
        {
            C3dParameterType.Byte => _data[index],
            C3dParameterType.Int16 => BinaryPrimitives.ReadInt16LittleEndian(_data.AsSpan(2 * index)),
            C3dParameterType.Single => BinaryPrimitives.ReadSingleLittleEndian(_data.AsSpan(4 * index)),
            _ => double.NaN,
        };
    }

    /// <summary>Element <paramref name="index"/> as an unsigned count: Int16 read as unsigned 16-bit
    /// (C3D writers store counts above 32767 that way), Byte as is, Single rounded. Null when not a count.</summary>
    public long? GetCount(int index)
    {
        if (index < 0 || index >= ElementCount)
        {
            return null;
        }
        switch (Type)
        {
            case C3dParameterType.Byte:
                return _data[index];
            case C3dParameterType.Int16:
                return BinaryPrimitives.ReadUInt16LittleEndian(_data.AsSpan(2 * index));
            case C3dParameterType.Single:
                var f = BinaryPrimitives.ReadSingleLittleEndian(_data.AsSpan(4 * index));
                return float.IsFinite(f) && f >= 0 && f < 4e9f ? (long)Math.Round(f) : null;
            default:
                return null;
        }
    }

    /// <summary>The strings of a character parameter: the first dimension is the string length, the
    /// product of the others the number of strings. Empty for a non-character parameter.</summary>
    public string[] GetStrings()
    {
        if (Type != C3dParameterType.Char)
        {
            return [];
        }
        if (_dimensions.Length <= 1)
        {
            return [C3dText.Decode(_data)];
        }
        var length = (int)_dimensions[0];
        var count = 1;
        for (var i = 1; i < _dimensions.Length; i++)
        {
            count *= _dimensions[i];
        }
        var strings = new string[count];
        for (var i = 0; i < count; i++)
        {
            strings[i] = length == 0 ? string.Empty : C3dText.Decode(_data.AsSpan(i * length, length));
        }
        return strings;
    }

    /// <summary>The text of a character parameter (all strings joined by nothing for 1-D, the first otherwise).</summary>
    public string GetText()
    {
        var strings = GetStrings();
        return strings.Length == 0 ? string.Empty : strings[0];
    }

    /// <summary>A scalar 16-bit integer parameter.</summary>
    public static C3dParameter Int16Scalar(int groupId, string name, int value, string description)
    {
        var data = new byte[2];
        BinaryPrimitives.WriteUInt16LittleEndian(data, unchecked((ushort)value));
        return new C3dParameter(groupId, name, C3dParameterType.Int16, [], data, description, false);
    }

    /// <summary>A 16-bit integer array parameter (1-D).</summary>
    public static C3dParameter Int16Array(int groupId, string name, ReadOnlySpan<int> values, string description)
    {
        var data = new byte[2 * values.Length];
        for (var i = 0; i < values.Length; i++)
        {
            BinaryPrimitives.WriteUInt16LittleEndian(data.AsSpan(2 * i), unchecked((ushort)values[i]));
        }
        return new C3dParameter(groupId, name, C3dParameterType.Int16, [(byte)values.Length], data, description, false);
    }

    /// <summary>A scalar float parameter.</summary>
    public static C3dParameter SingleScalar(int groupId, string name, float value, string description)
    {
        var data = new byte[4];
        BinaryPrimitives.WriteSingleLittleEndian(data, value);
        return new C3dParameter(groupId, name, C3dParameterType.Single, [], data, description, false);
    }

    /// <summary>A 1-D character parameter holding one string.</summary>
    public static C3dParameter Text(int groupId, string name, string value, string description)
    {
        var bytes = C3dText.Encode(value, MaxDimension);
        if (bytes.Length == 0)
        {
            bytes = [(byte)' '];
        }
        return new C3dParameter(groupId, name, C3dParameterType.Char, [(byte)bytes.Length], bytes, description, false);
    }

    /// <summary>A 2-D character parameter holding <paramref name="values"/> (at most 255), space padded
    /// to the longest (at least 1, at most 255 bytes).</summary>
    public static C3dParameter Strings(int groupId, string name, IReadOnlyList<string> values, string description)
    {
        if (values.Count > MaxDimension)
        {
            throw new ArgumentOutOfRangeException(nameof(values), values.Count, "a C3D string array holds at most 255 strings");
        }
        var encoded = new byte[values.Count][];
        var length = 1;
        for (var i = 0; i < values.Count; i++)
        {
            encoded[i] = C3dText.Encode(values[i], MaxDimension);
            length = Math.Max(length, encoded[i].Length);
        }
        var data = new byte[length * values.Count];
        data.AsSpan().Fill((byte)' ');
        for (var i = 0; i < values.Count; i++)
        {
            encoded[i].CopyTo(data.AsSpan(i * length));
        }
        return new C3dParameter(groupId, name, C3dParameterType.Char, [(byte)length, (byte)values.Count], data, description, false);
    }
}
