#!/usr/bin/env python3
"""shim_bench.py (tools/shim_bench) runs every section at small sizes, in one round, and its
JSON holds every row docs/shim.md's Cost section prints: each configuration and input at each
size, timed with and without the shim and alone, glmark2's scenes, the breakdown and the fits;
and the texture uploads' rows of its Texture packs section.
Timings are not asserted, only that they were taken (positive, finite).

  shim_bench_smoke.py SHIM_BENCH BUILD_DIR
"""
import json
import math
import os
import subprocess
import sys
import tempfile

SIZES = ["96x64"]
SCALING_SIZES = ["96x64", "128x96"]
CONFIGS = ["global", "zones auto, flat frame", "8 zones, multiscale", "8 zones, pyramid"]
SRGB, LINEAR = "sRGB-encoded", "linear"
TEXTURE_ROWS = ["without the shim", "shim, texture variables unset",
                "HDRSHIM_TEXTURE_PACK, texture not in it", "HDRSHIM_TEXTURE_DUMP",
                "a copy into newly allocated memory (no GL, no shim)",
                "HDRSHIM_TEXTURE_PACK, texture replaced",
                "from a pixel unpack buffer, shim, texture variables unset",
                "from a pixel unpack buffer, HDRSHIM_TEXTURE_PACK, texture not in it"]
GLMARK2 = ["build", "texture", "shading:shading=phong", "bump:bump-render=normals"]


def positive(row, keys, what):
    for key in keys:
        value = row.get(key)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            sys.exit(f"{what}: {key} is {value!r}, not a positive number")


def main():
    shim_bench, build = sys.argv[1:3]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "out.json")
        command = [sys.executable, shim_bench, "--build", build, "--sizes", *SIZES,
                   "--fps-sizes", *SIZES, "--scaling-sizes", *SCALING_SIZES, "--rounds", "1",
                   "--texture-sizes", "64", "--json", path]
        result = subprocess.run(command, capture_output=True, text=True, timeout=240)
        if result.returncode != 0:
            sys.exit(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
        with open(path) as f:
            out = json.load(f)
    for heading in ("Added inside the shim", "Where the global operator's time goes",
                    "Frame rates with and without the shim", "Cost against size", "The HUD",
                    "The keys and live reload", "Texture uploads"):
        if f"#### {heading}" not in result.stdout:
            sys.exit(f"the Markdown has no table '{heading}':\n{result.stdout}")

    cost = {(r["size"], r["config"], r["input"]): r for r in out["cost"]}
    expected = {(s, c, i) for s in SIZES for c in CONFIGS
                for i in ([SRGB] if c.startswith("8 zones") else [SRGB, LINEAR])}
    if set(cost) != expected:
        sys.exit(f"cost rows {sorted(cost)}, not {sorted(expected)}")
    for key, row in cost.items():
        positive(row, ("without_ms", "with_ms", "copy_ms", "alone_ms", "alone_copy_ms"), key)

    if [r["size"] for r in out["where"]] != SIZES:
        sys.exit(f"where rows: {out['where']}")
    positive(out["where"][0], ("alone_ms", "copy_ms", "switch_ms"), "where")

    programs = {r["program"] for r in out["fps"]}
    wanted = {f"glmark2 {s}" for s in GLMARK2} | {f"frame_loop, {c}" for c in CONFIGS}
    if programs != wanted:
        sys.exit(f"frame-rate rows {sorted(programs)}, not {sorted(wanted)}")
    for row in out["fps"]:
        positive(row, ("fps_without", "fps_with", "ratio"), row["program"])

    fits = out["scaling"]["fits"]
    if set(fits) != {"global", "8 zones, pyramid"}:
        sys.exit(f"fits for {sorted(fits)}")
    if sorted((r["config"], r["size"]) for r in out["scaling"]["rows"]) != sorted(
            (c, s) for c in fits for s in SCALING_SIZES):
        sys.exit(f"scaling rows: {out['scaling']['rows']}")
    if [r["size"] for r in out["hud"]] != SIZES:
        sys.exit(f"hud rows: {out['hud']}")
    positive(out["hud"][0], ("shim_ms", "hud_ms", "copy_ms"), "hud")
    if [r["size"] for r in out["controls"]["rows"]] != SIZES:
        sys.exit(f"controls rows: {out['controls']}")
    positive(out["controls"]["rows"][0], ("off_ms", "on_ms", "copy_ms"), "controls")
    positive(out["controls"], ("keymap_us", "inotify_us"), "controls")
    if [r["row"] for r in out["textures"]] != TEXTURE_ROWS:
        sys.exit(f"texture rows: {out['textures']}")
    for row in out["textures"]:
        positive(row, ("mb", "upload_ms", "ms_per_mb"), row["row"])
    print("shim_bench printed every table")


if __name__ == "__main__":
    main()
