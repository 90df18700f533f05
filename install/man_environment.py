#!/usr/bin/env python3
"""hdrshim.1's ENVIRONMENT entries from the parameter table: `HDRTM parameters` prints it as
Markdown (docs/parameters.md); each row with a variable becomes a help2man include entry.
The columns are found by their headers, so added columns change nothing here.
    man_environment.py HDRTM OUT.h2m"""
import subprocess
import sys


def roff(text):
    """Markdown cell text as roff: no backticks, backslashes and hyphens escaped."""
    text = text.replace("\\", "\\e").replace("`", "").replace("-", "\\-")
    return "\\&" + text if text.startswith((".", "'")) else text


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: man_environment.py HDRTM OUT.h2m")
    table = subprocess.run([sys.argv[1], "parameters"], check=True, capture_output=True,
                           text=True).stdout
    rows = [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in table.splitlines() if line.startswith("|")]
    header, body = rows[0], rows[2:]  # rows[1] is the |---| line
    column = {name: header.index(name)
              for name in ("variable", "launcher", "range", "default", "meaning")}
    out = ["[ENVIRONMENT]"]
    for row in body:
        if len(row) != len(header):
            sys.exit(f"man_environment.py: a row of {len(row)} cells, not {len(header)}: {row}")
        cell = {name: row[i] for name, i in column.items()}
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
    with open(sys.argv[2], "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
