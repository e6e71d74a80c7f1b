"""Writes a vdyn table CSV: `#` provenance lines, a header of column names, then the rows of a
regular grid in nested order (first variable slowest). Numbers use a fixed `%.12g` format so
the output is byte-identical from run to run."""

import os


def grid(start, stop, count):
    """`count` equally spaced points from `start` to `stop` inclusive; each point is computed
    from its index (no accumulated rounding), so the grid is regular to the last digit."""
    step = (stop - start) / (count - 1)
    return [start + i * step for i in range(count)]


def format_number(v):
    text = "%.12g" % v
    # "-0" would be a legal number but reads oddly in a table.
    return "0" if text in ("-0", "0") else text


def write_table(path, provenance, columns, rows):
    """`provenance`: a list of comment lines (without the `#`); `rows`: sequences of numbers."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        for line in provenance:
            f.write("# " + line + "\n")
        f.write(",".join(columns) + "\n")
        for row in rows:
            if len(row) != len(columns):
                raise ValueError(f"{path}: row of {len(row)} values for {len(columns)} columns")
            f.write(",".join(format_number(v) for v in row) + "\n")


def tables_dir():
    """models/tables, next to this script's folder."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tables")
