#!/usr/bin/env python3
"""What the shim costs a frame, measured honestly on any driver (docs/shim.md, "Cost").

frame_loop (a GLX program whose frame is one full-screen pass of radiance and a swap) runs on
an Xvfb window with and without libhdrshim.so; the shim's added milliseconds per frame are
given in copies, the unit of tonemap/frame_bench.hpp that frame_loop measures interleaved with
its frames, and beside the pipeline alone (hdrtm bench, in its own copies) on the same pixels.
Sections (the tables printed, in Markdown):

  cost     --sizes x {global, zones auto on a flat frame, 8 zones multiscale, 8 zones pyramid} x
           {the input a GLX program gets (sRGB-encoded), linear; the 8-zone rows sRGB only}
  where    global: the shim's time beyond the pipeline, taken apart (the program's draw into
           the float framebuffer, the frame boundary, context switches, the hooks, dither, an
           MSAA resolve)
  fps      glmark2 scenes and frame_loop with and without the shim at --fps-sizes: frame-rate
           ratios
  scaling  global and 8 pyramid zones at --scaling-sizes: linear in pixels?
  hud      global at --sizes with and without HDRSHIM_HUD=1 (every line and the plot): the
           HUD's milliseconds a frame, in copies
  controls global at --sizes with the keys and live reload off (HDRSHIM_TOGGLE_KEY and
           _CYCLE_KEY none, no config folder: no X connection, no inotify descriptor) and on
           (both keys, a watched hdrshim.conf), in copies; and their primitives alone
           (controls_cost: an XQueryKeymap round trip, an empty inotify read), in µs
  textures texture uploads (upload_loop, RGBA8 at --texture-sizes) without the shim, under it
           with the texture variables unset, with a texture pack that lacks them, with a dump,
           with a pack that replaces them: ms per MB uploaded (textures.py)

All sections run in one loop of --rounds rounds, so that a change of the machine's load falls
on every row alike; within a round, the runs with and without the shim and the pipeline alone
are next to each other. Tables give medians over the rounds. The 8-zone configurations (over
a hundred copies, no target) run in the first --heavy-rounds rounds only: they are most of the
time. Every frame_loop run under the shim is checked to have been tone-mapped.

  shim_bench.py --build build [--sections cost where fps scaling] [--rounds 3] [--json FILE]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from runs import (Build, clean_environment, frame_loop, glmark2_fps, pipeline_alone,  # noqa: E402
                  start_xvfb)
from textures import measure_textures, texture_table  # noqa: E402
from tables import (GLMARK2_SCENES, CONFIGS, GLOBAL, INPUTS, PYRAMID, controls_table,  # noqa: E402
                    cost_table, fps_table, hud_table, in_copies, scaling_table, targets,
                    where_table)

PLAIN_FRAMES = 15  # frame_loop's timed frames without the shim
GLMARK2_SECONDS = 2
SIDE_BY_SIDE_FRAMES = 36  # small costs beside the frames' spread: more frames a run


def progress(message):
    print(f"shim_bench: {message}", file=sys.stderr, flush=True)


def cost_pairs(size, args, heavy):
    """The (configuration, input) pairs timed at `size` in a round: what the sections ask for
    there, the 8-zone ones only in a heavy round."""
    pairs = []
    if "cost" in args.sections and size in args.sizes:
        pairs += [(c, i) for c in CONFIGS for i in (INPUTS if not c.heavy else INPUTS[:1])]
    if "fps" in args.sections and size in args.fps_sizes:
        pairs += [(c, INPUTS[0]) for c in CONFIGS]
    if "scaling" in args.sections and size in args.scaling_sizes:
        pairs += [(GLOBAL, INPUTS[0]), (PYRAMID, INPUTS[0])]
    unique = []
    for p in pairs:
        if p not in unique and (heavy or not p[0].heavy):
            unique.append(p)
    return unique


def measure_cost(build, display, size, pairs, samples):
    """One round at one size: frame_loop without the shim (each scene the pairs need), then each
    pair with the shim and the pipeline alone. Returns the round's runs by key."""
    runs = {}
    for scene in dict.fromkeys(c.scene for c, _ in pairs):
        runs[("plain", scene)] = frame_loop(build, display, size, PLAIN_FRAMES, scene=scene)
    for config, (label, input_env, bench_input) in pairs:
        shim_env = {**config.env_dict, **dict(input_env)}
        shim = frame_loop(build, display, size, config.frames, shim_env, scene=config.scene)
        alone = pipeline_alone(build, size, config.bench_frames, config.bench_args, bench_input)
        plain = runs[("plain", config.scene)]
        runs[(config.name, label)] = (shim, alone)
        added, copy, copies = in_copies(plain, shim)
        samples.setdefault((size, config.name, label), []).append({
            "without_ms": plain["frame_ms"], "with_ms": shim["frame_ms"], "added_ms": added,
            "copy_ms": copy, "copies": copies, "fps_ratio": plain["frame_ms"] / shim["frame_ms"],
            "alone_ms": alone["frame_ms"], "alone_copy_ms": alone["copy_ms"],
            "alone_copies": alone["copies"], "beyond_ms": added - alone["frame_ms"]})
    return runs


def measure_where(build, display, size, runs, samples):
    """The global operator's added time at `size`, taken apart: each part a difference of two
    runs of this round (the plain and global runs of the cost section where it ran them)."""
    env, n = {**GLOBAL.env_dict, **dict(INPUTS[0][1])}, GLOBAL.frames

    def run(shim_env=None, **kw):
        return frame_loop(build, display, size, n, shim_env, **kw)

    plain = runs.get(("plain", "hdr")) or run()
    shim, alone = runs.get((GLOBAL.name, INPUTS[0][0])) or (
        run(env), pipeline_alone(build, size, GLOBAL.bench_frames, GLOBAL.bench_args, "srgb"))
    no_dither = run({**env, "HDRSHIM_DITHER": "0"})
    off = run({**env, "HDRSHIM": "0"})
    plain_split, shim_split = run(split=True), run(env, split=True)
    plain_msaa, shim_msaa = run(samples=4), run(env, samples=4)
    added, copy, copies = in_copies(plain, shim)
    samples.setdefault(size, []).append({
        "added_ms": added, "copy_ms": copy, "copies": copies, "alone_ms": alone["frame_ms"],
        "beyond_ms": added - alone["frame_ms"],
        "beyond_copies": (added - alone["frame_ms"]) / copy,
        "draw_ms": shim_split["draw_ms"] - plain_split["draw_ms"],
        "boundary_beyond_ms": shim_split["swap_ms"] - plain_split["swap_ms"] - alone["frame_ms"],
        "hooks_ms": off["frame_ms"] - plain["frame_ms"],
        "dither_ms": shim["frame_ms"] - no_dither["frame_ms"],
        "resolve_ms": (shim_msaa["frame_ms"] - plain_msaa["frame_ms"]) - added})


def side_by_side(build, display, size, env_a, env_b, keys, samples):
    """frame_loop under the shim with `env_a` and with `env_b`, one after the other, their
    frame ms under `keys`, and the second's added ms in the copies both runs measured."""
    a = frame_loop(build, display, size, SIDE_BY_SIDE_FRAMES, env_a)
    b = frame_loop(build, display, size, SIDE_BY_SIDE_FRAMES, env_b)
    added, copy, copies = in_copies(a, b)
    samples.setdefault(size, []).append({keys[0]: a["frame_ms"], keys[1]: b["frame_ms"],
                                         "added_ms": added, "copy_ms": copy, "copies": copies})


def measure_hud(build, display, size, samples):
    """The HUD's added time at `size`: the global operator with and without it."""
    side_by_side(build, display, size, GLOBAL.env_dict, {**GLOBAL.env_dict, "HDRSHIM_HUD": "1"},
                 ("shim_ms", "hud_ms"), samples)


def measure_controls(build, display, size, samples):
    """The keys' and live reload's added time at `size`: the global operator with both off
    and with both on."""
    with tempfile.TemporaryDirectory() as tmp:
        watched = os.path.join(tmp, "watched")
        os.makedirs(os.path.join(watched, "hdrshim"))
        with open(os.path.join(watched, "hdrshim", "hdrshim.conf"), "w") as f:
            f.write("key=0.18\n")
        off = {**GLOBAL.env_dict, "HDRSHIM_TOGGLE_KEY": "none", "HDRSHIM_CYCLE_KEY": "none",
               "XDG_CONFIG_HOME": os.path.join(tmp, "none")}
        on = {**GLOBAL.env_dict, "XDG_CONFIG_HOME": watched}
        side_by_side(build, display, size, off, on, ("off_ms", "on_ms"), samples)


def controls_primitives(build, display):
    """controls_cost's JSON: the primitives' microseconds a call."""
    out = subprocess.run([build.controls_cost], env=clean_environment(display), check=True,
                         capture_output=True, text=True, timeout=600).stdout
    return json.loads(out.strip().splitlines()[-1])


def context_switch_ms(build, display, size):
    """The shim's context switches per frame by its own clock (cpu_ms), the median over the
    frames after the first three (shaders compile, auto paths time trials). Its own run:
    statistics turn on per-stage timing, which finishes each stage."""
    stats = frame_loop(build, display, size, 8, GLOBAL.env_dict, stats=True)["stats"]
    values = sorted(s["cpu_ms"]["switch_to_private"] + s["cpu_ms"]["switch_back"]
                    for s in stats[3:])
    return values[len(values) // 2]


def measure_fps(build, display, size, samples):
    for scene in GLMARK2_SCENES:
        benchmark = f"{scene}:duration={GLMARK2_SECONDS}"
        without = glmark2_fps(build, display, size, benchmark)
        with_shim = glmark2_fps(build, display, size, benchmark, GLOBAL.env_dict)
        samples.setdefault((f"glmark2 {scene}", size), []).append(
            {"fps_without": without, "fps_with": with_shim, "ratio": with_shim / without})


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="the build tree")
    parser.add_argument("--sections", nargs="+",
                        default=["cost", "where", "fps", "scaling", "hud", "controls", "textures"],
                        choices=["cost", "where", "fps", "scaling", "hud", "controls", "textures"])
    parser.add_argument("--sizes", nargs="+", default=["640x360", "1280x720", "1920x1080"],
                        help="the cost and where sections' window sizes")
    parser.add_argument("--fps-sizes", nargs="+", default=["640x360", "1920x1080"])
    parser.add_argument("--scaling-sizes", nargs="+",
                        default=["1280x720", "1920x1080", "2560x1440", "3840x2160"])
    parser.add_argument("--texture-sizes", nargs="+", type=int, default=[256, 1024],
                        help="the textures section's texture sides")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (medians)")
    parser.add_argument("--heavy-rounds", type=int, default=1,
                        help="the rounds (the first ones) that time the 8-zone configurations")
    parser.add_argument("--json", help="write every number here")
    args = parser.parse_args()
    if args.rounds < 1 or not 0 <= args.heavy_rounds <= args.rounds:
        parser.error("--rounds must be at least 1, --heavy-rounds 0..--rounds")
    for size in args.sizes + args.fps_sizes + args.scaling_sizes:
        w, _, h = size.partition("x")
        if not (w.isdigit() and h.isdigit() and 0 < int(w) <= 16384 and 0 < int(h) <= 16384):
            parser.error(f"a size is WxH, sides 1..16384: {size}")
    if "scaling" in args.sections and len(set(args.scaling_sizes)) < 2:
        parser.error("the scaling section needs two sizes at least")
    return args


def main():
    args = parse_arguments()
    build = Build(args.build)
    sizes = list(dict.fromkeys(args.sizes + args.fps_sizes + args.scaling_sizes))
    server, display = start_xvfb(max(int(s.split("x")[0]) for s in sizes),
                                 max(int(s.split("x")[1]) for s in sizes))
    load_start = os.getloadavg()
    cost, where, fps, hud, controls, primitives, textures = {}, {}, {}, {}, {}, [], {}
    try:
        for r in range(args.rounds):
            for size in sizes:
                progress(f"round {r + 1}/{args.rounds}, {size}")
                pairs = cost_pairs(size, args, heavy=r < args.heavy_rounds)
                runs = measure_cost(build, display, size, pairs, cost)
                if "where" in args.sections and size in args.sizes:
                    measure_where(build, display, size, runs, where)
                if "fps" in args.sections and size in args.fps_sizes:
                    measure_fps(build, display, size, fps)
                if "hud" in args.sections and size in args.sizes:
                    measure_hud(build, display, size, hud)
                if "controls" in args.sections and size in args.sizes:
                    measure_controls(build, display, size, controls)
            if "controls" in args.sections:
                primitives.append(controls_primitives(build, display))
            if "textures" in args.sections:
                for side in args.texture_sizes:
                    progress(f"round {r + 1}/{args.rounds}, textures {side}x{side}")
                    measure_textures(build, display, side, textures)
        switches = {size: context_switch_ms(build, display, size) for size in args.sizes} \
            if "where" in args.sections else {}
    finally:
        server.terminate()
        server.wait()
    load_end = os.getloadavg()

    command = " ".join(["python3", "tools/shim_bench/shim_bench.py"] + sys.argv[1:])
    print(f"`{command}`: "
          f"{args.rounds} rounds ({args.heavy_rounds} for the 8-zone rows), load average "
          f"{load_start[0]:.2f} at the start, {load_end[0]:.2f} at the end.")
    result = {"rounds": args.rounds, "heavy_rounds": args.heavy_rounds,
              "load_average": [load_start, load_end]}
    if "cost" in args.sections:
        print("\n#### Added inside the shim, and the pipeline alone\n")
        result["cost"] = cost_table(cost, args.sizes)
        print()
        result["targets"] = targets(result["cost"])
    if "where" in args.sections:
        print("\n#### Where the global operator's time goes, beyond the pipeline\n")
        result["where"] = where_table(where, switches)
    if "fps" in args.sections:
        print("\n#### Frame rates with and without the shim\n")
        result["fps"] = fps_table(fps, cost, args.fps_sizes)
    if "scaling" in args.sections:
        print("\n#### Cost against size\n")
        result["scaling"] = scaling_table(cost, args.scaling_sizes)
    if "hud" in args.sections:
        print("\n#### The HUD\n")
        result["hud"] = hud_table(hud)
    if "controls" in args.sections:
        print("\n#### The keys and live reload\n")
        result["controls"] = controls_table(controls, primitives)
    if "textures" in args.sections:
        print("\n#### Texture uploads\n")
        result["textures"] = texture_table(textures, args.texture_sizes)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
