namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>One column the writer emits: the texts of its Type, Name, ID, Parent, component and axis rows.</summary>
internal readonly record struct MotiveCsvWriterColumn(string Type, string Name, string Id, string Parent, string Component, string Axis);
