#!/usr/bin/env python3
"""frame_loop (tools/shim_bench), the program shim_bench.py times, runs and prints its numbers
without the shim and under it, and under it is tone-mapped as shim_bench counts it: every
frame through the shim, its output read as sRGB-encoded (HDRSHIM_INPUT=auto on a window that
never enabled GL_FRAMEBUFFER_SRGB). Timings are not asserted, only that they were taken.

  frame_loop_smoke.py FRAME_LOOP SHIM DISPLAY_FILE
"""
import json
import os
import subprocess
import sys
import tempfile

WARM_UP = 3  # frame_loop's untimed frames
FRAMES = 4


def run(frame_loop, env, *extra):
    command = [frame_loop, "96", "64", str(FRAMES), *extra]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=60)
    if result.returncode != 0:
        sys.exit(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
    out = json.loads(result.stdout)
    for key in ("frame_ms", "copy_ms") + (("draw_ms", "swap_ms") if "--split" in extra else ()):
        if not out.get(key, 0) > 0:
            sys.exit(f"{' '.join(command)}: {key} is not positive: {result.stdout}")
    for key in ("frame_samples_ms", "copy_samples_ms"):
        if len(out[key]) != FRAMES or not all(v > 0 for v in out[key]):
            sys.exit(f"{' '.join(command)}: {key} is not {FRAMES} positive samples")
    if (out["width"], out["height"], out["frames"]) != (96, 64, FRAMES):
        sys.exit(f"{' '.join(command)}: the JSON names another run: {result.stdout}")
    return result


def main():
    frame_loop, shim, display_file = sys.argv[1:4]
    with open(display_file) as f:
        display = ":" + f.read().strip()
    env = {k: v for k, v in os.environ.items() if not k.startswith("HDRSHIM") and
           k != "LD_PRELOAD"}
    env["DISPLAY"] = display
    run(frame_loop, env)
    run(frame_loop, env, "--scene", "flat", "--split", "--samples", "4")
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "stats.jsonl")
        shim_env = dict(env, LD_PRELOAD=shim, HDRSHIM_STATS=stats, HDRSHIM_LOG="info")
        result = run(frame_loop, shim_env)
        if "warning" in result.stderr:
            sys.exit(f"the shim warned:\n{result.stderr}")
        with open(stats) as f:
            lines = [json.loads(line) for line in f]
        if len(lines) != WARM_UP + FRAMES:
            sys.exit(f"{len(lines)} frames went through the shim, not {WARM_UP + FRAMES}")
        for line in lines:
            if (line["api"], line["width"], line["height"], line["input"]) != \
                    ("glx", 96, 64, "expand"):
                sys.exit(f"a frame the shim saw is not frame_loop's as counted: {line}")
        run(frame_loop, dict(shim_env, HDRSHIM_ZONES="8"), "--split")
    print("frame_loop ran with and without the shim")


if __name__ == "__main__":
    main()
