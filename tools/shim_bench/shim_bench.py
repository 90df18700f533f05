#!/usr/bin/env python3
"""The shim's cost per frame, measured: frame_loop (a cheap GLX program) runs on an Xvfb
window with and without libhdrshim.so, at each size and shim configuration, and glmark2's
scenes run with and without it. The added milliseconds per frame are also given in copies:
the median time of one full-screen RGBA16F -> window blit that frame_loop measures in the
run without the shim. Prints a Markdown table; --json writes the numbers.

  shim_bench.py --build build [--sizes 1280x720 1920x1080] [--json out.json]
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

CONFIGS = [  # name, environment, frames
    ("global (zones 0)", {"HDRSHIM_ZONES": "0"}, 20),
    # frame_loop's frame is one flat colour: every block settled, the local operator left out.
    ("zones auto (flat frame)", {"HDRSHIM_ZONES": "auto", "HDRSHIM_BLUR": "pyramid"}, 20),
    ("8 zones, pyramid", {"HDRSHIM_ZONES": "8", "HDRSHIM_BLUR": "pyramid"}, 6),
    ("8 zones, exact", {"HDRSHIM_ZONES": "8", "HDRSHIM_BLUR": "exact"}, 4),
]
GLMARK2_SCENES = ["build:duration=2", "shading:shading=phong:duration=2", "texture:duration=2"]


def start_xvfb():
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "2048x1200x24", "-nolisten", "tcp"],
        pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        display = f.readline().strip()
    if not display:
        sys.exit("shim_bench: Xvfb did not start")
    return server, ":" + display


def shim_path(build):
    """build/$LIB/libhdrshim.so where the build has the multiarch layout, else build/lib/
    (cmake/Multilib.cmake)."""
    if glob.glob(os.path.join(build, "lib", "*-linux-gnu*", "libhdrshim.so")):
        return os.path.join(build, "$LIB", "libhdrshim.so")
    return os.path.join(build, "lib", "libhdrshim.so")


def run(command, env):
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        sys.exit(f"shim_bench: {' '.join(command)} failed:\n{result.stdout}{result.stderr}")
    return result.stdout


def median(values):
    values = sorted(values)
    return values[len(values) // 2] if values else float("nan")


def frame_loop(build, display, size, frames, shim_env, statistics=False):
    """frame_loop's numbers; with `statistics`, the shim's median context-switch cost instead
    (statistics turn on GPU timer queries, which wait: they are not timed together)."""
    env = dict(os.environ, DISPLAY=display)
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "stats.jsonl")
        if shim_env is not None:
            env.update(shim_env, LD_PRELOAD=shim_path(build),
                       HDRSHIM_DT="0.016")
            if statistics:
                env["HDRSHIM_STATS"] = stats
        w, h = size.split("x")
        out = run([os.path.join(build, "tools", "shim_bench", "frame_loop"), w, h, str(frames)], env)
        if statistics:
            lines = [json.loads(l) for l in open(stats)][2:]  # the first frames compile shaders
            return median([l["cpu_ms"]["switch_to_private"] + l["cpu_ms"]["switch_back"]
                           for l in lines])
        return json.loads(out.strip().splitlines()[-1])


def glmark2_fps(display, shim, build):
    env = dict(os.environ, DISPLAY=display)
    if shim:
        env["LD_PRELOAD"] = shim_path(build)
    command = ["glmark2", "-s", "640x360"]
    for scene in GLMARK2_SCENES:
        command += ["-b", scene]
    out = run(command, env)
    return [float(x) for x in re.findall(r"FPS: (\d+)", out)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--sizes", nargs="+", default=["1280x720", "1920x1080"])
    parser.add_argument("--json")
    parser.add_argument("--no-glmark2", action="store_true")
    args = parser.parse_args()
    server, display = start_xvfb()
    try:
        rows = []
        for size in args.sizes:
            plain = frame_loop(args.build, display, size, 30, None)
            for name, env, frames in CONFIGS:
                shim = frame_loop(args.build, display, size, frames, env)
                shim["switch_ms"] = frame_loop(args.build, display, size, 6, env, statistics=True)
                added = shim["frame_ms"] - plain["frame_ms"]
                rows.append({"size": size, "config": name, "plain_frame_ms": plain["frame_ms"],
                             "shim_frame_ms": shim["frame_ms"], "added_ms": added,
                             "copy_ms": plain["copy_ms"], "copies": added / plain["copy_ms"],
                             "switch_ms": shim["switch_ms"]})
        glmark2 = []
        if not args.no_glmark2:
            without, with_shim = glmark2_fps(display, False, args.build), glmark2_fps(display, True, args.build)
            for scene, a, b in zip(GLMARK2_SCENES, without, with_shim):
                glmark2.append({"scene": scene, "fps_without": a, "fps_with": b, "ratio": b / a})
    finally:
        server.terminate()
    print("| size | shim | frame without (ms) | frame with (ms) | added (ms) | copy (ms) | added in copies | context switches (ms) |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['size']} | {r['config']} | {r['plain_frame_ms']:.2f} | {r['shim_frame_ms']:.2f} | "
              f"{r['added_ms']:.2f} | {r['copy_ms']:.3f} | {r['copies']:.1f} | {r['switch_ms']:.3f} |")
    if glmark2:
        print()
        print("| glmark2 scene (640x360) | FPS without | FPS with | ratio |")
        print("| --- | ---: | ---: | ---: |")
        for g in glmark2:
            print(f"| {g['scene']} | {g['fps_without']:.0f} | {g['fps_with']:.0f} | {g['ratio']:.2f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"frames": rows, "glmark2": glmark2}, f, indent=2)


if __name__ == "__main__":
    main()
