#!/usr/bin/env python3
"""hdrshim.1's ENVIRONMENT entries from the parameter table: `HDRTM parameters` prints it as
Markdown (docs/parameters.md); each row with a variable becomes a help2man include entry.
The shim's few variables outside the table (HDRSHIM_CONFIG, ...) come from docs/shim.md's
table of every variable, which tests/parameters checks against the parameter table. The
columns are found by their headers, so added columns change nothing here.
    man_environment.py HDRTM SHIM_MD OUT.h2m"""
import subprocess
import sys


def roff(text):
    """Markdown cell text as roff: no backticks, backslashes and hyphens escaped."""
    text = text.replace("\\", "\\e").replace("`", "").replace("-", "\\-")
    return "\\&" + text if text.startswith((".", "'")) else text


def table(lines, first_header, columns):
    """The rows of the Markdown table whose header starts with first_header, as dicts of the
    named columns."""
    lines = [line.strip() for line in lines]
    start = next((i for i, line in enumerate(lines)
                  if line.startswith("| " + first_header + " |")), None)
    if start is None:
        sys.exit(f"man_environment.py: no table with the column {first_header}")
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip("|").split("|")])
    header, body = rows[0], rows[2:]  # rows[1] is the |---| line
    missing = [name for name in columns.values() if name not in header]
    if missing:
        sys.exit(f"man_environment.py: the table has no column {missing}")
    out = []
    for row in body:
        if len(row) != len(header):
            sys.exit(f"man_environment.py: a row of {len(row)} cells, not {len(header)}: {row}")
        out.append({ours: row[header.index(theirs)] for ours, theirs in columns.items()})
    return out


def main():
    if len(sys.argv) != 4:
        sys.exit("usage: man_environment.py HDRTM SHIM_MD OUT.h2m")
    parameters = subprocess.run([sys.argv[1], "parameters"], check=True, capture_output=True,
                                text=True).stdout.splitlines()
    names = ("variable", "launcher", "range", "default", "meaning")
    rows = table(parameters, "name", {n: n for n in names})
    listed = {row["variable"] for row in rows}
    with open(sys.argv[2], encoding="utf-8") as f:
        shim = table(f, "variable", {"variable": "variable", "launcher": "option",
                                     "range": "range", "default": "default",
                                     "meaning": "meaning"})
    rows += [row for row in shim if row["variable"] not in listed]
    out = ["[ENVIRONMENT]"]
    for cell in rows:
        if cell["variable"] in ("", "—"):
            continue
        details = []
        if cell["launcher"] != "—":
            details.append("option " + cell["launcher"])
        details.append("range " + cell["range"])
        details.append("default " + cell["default"])
        out += [".TP", ".B " + roff(cell["variable"]),
                roff(cell["meaning"] + " (" + "; ".join(details) + ")")]
    if len(out) == 1:
        sys.exit("man_environment.py: no variable in the parameter table")
    with open(sys.argv[3], "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
