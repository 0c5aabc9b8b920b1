namespace MarkerRepair.Takes.MotiveCsv;

/// <summary>One header row of a Motive CSV file: its 1-based line number and its cells (unquoted, verbatim).</summary>
internal sealed record MotiveHeaderRow(int Line, List<string> Cells)
{
    /// <summary>The cell at a 0-based column, or empty past the end of the row.</summary>
    public string Cell(int column) => column < Cells.Count ? Cells[column] : string.Empty;

    /// <summary>Index of the last cell that is not blank, or -1.</summary>
    public int LastNonBlank()
    {
        for (var i = Cells.Count - 1; i >= 0; i--)
        {
            if (!string.IsNullOrWhiteSpace(Cells[i]))
            {
                return i;
            }
        }
        return -1;
    }
}
