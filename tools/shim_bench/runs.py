"""The programs shim_bench.py times, each run once: Xvfb, frame_loop with or without the shim,
the pipeline alone (hdrtm bench) and glmark2. Every run starts from a clean environment (no
HDRSHIM_* or LD_PRELOAD of the caller's), and a run under the shim is checked to have tone
mapped its window: a shim that fell back to pass-through would time nothing."""
import json
import os
import re
import subprocess
import sys
import tempfile


def fail(message):
    sys.exit(f"shim_bench: {message}")


def start_xvfb(width, height):
    """An Xvfb whose screen holds a width x height window; (server, display)."""
    read, write = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", f"{width}x{height}x24",
         "-nolisten", "tcp", "-noreset"],
        pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    with os.fdopen(read) as f:
        display = f.readline().strip()
    if not display:
        fail("Xvfb did not start")
    return server, ":" + display


def elf_class(path):
    """1 for a 32-bit ELF file, 2 for a 64-bit one, None for anything else or a missing file."""
    try:
        with open(path, "rb") as f:
            header = f.read(5)
    except OSError:
        return None
    return header[4] if len(header) == 5 and header[:4] == b"\x7fELF" else None


class Build:
    """Where the shim, frame_loop and hdrtm are in a build tree (cmake/Multilib.cmake puts the
    shim under lib/<triplet>/ where there is a multiarch layout, else under lib/)."""

    def __init__(self, root):
        self.root = root
        self.frame_loop = os.path.join(root, "tools", "shim_bench", "frame_loop")
        # A build with the 32-bit shim beside has two triplets: the one of frame_loop's ELF class.
        triplets = sorted(d for d in os.listdir(os.path.join(root, "lib"))
                          if os.path.exists(os.path.join(root, "lib", d, "libhdrshim.so"))) \
            if os.path.isdir(os.path.join(root, "lib")) else []
        same = [d for d in triplets
                if elf_class(os.path.join(root, "lib", d, "libhdrshim.so"))
                == elf_class(self.frame_loop)]
        chosen = (same or triplets or [""])[0]
        self.shim = os.path.join(root, "lib", chosen, "libhdrshim.so")
        self.hdrtm = os.path.join(root, "tools", "hdrtm", "hdrtm")
        self.controls_cost = os.path.join(root, "tools", "shim_bench", "controls_cost")
        for path in (self.shim, self.frame_loop, self.hdrtm, self.controls_cost):
            if not os.path.exists(path):
                fail(f"{path} is missing: build the targets hdrshim, hdrshim_impl, frame_loop, "
                     "controls_cost and hdrtm first")


def clean_environment(display=None):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("HDRSHIM") and k != "LD_PRELOAD"}
    if display:
        env["DISPLAY"] = display
    return env


def run(command, env):
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        fail(f"{' '.join(command)} exited {result.returncode}:\n{result.stdout}{result.stderr}")
    return result.stdout, result.stderr


def shim_environment(build, display, shim_env):
    env = clean_environment(display)
    env.update(shim_env, LD_PRELOAD=build.shim, HDRSHIM_DT="0.016", HDRSHIM_LOG="info")
    return env


def check_tone_mapped(stderr, size, shim_env, command):
    """The shim says `tone mapping WxH` once per context it redirects, and warns on a
    fallback; with HDRSHIM=0 it does neither."""
    if "warning" in stderr:
        fail(f"the shim warned in {' '.join(command)}:\n{stderr}")
    if shim_env.get("HDRSHIM") != "0" and f"tone mapping {size}" not in stderr:
        fail(f"the shim did not tone-map {size} in {' '.join(command)}:\n{stderr}")


def frame_loop(build, display, size, frames, shim_env=None, scene="hdr", split=False,
               samples=1, stats=False):
    """frame_loop's JSON (frame_ms, copy_ms, ...); `shim_env` None runs it without the shim.
    With `stats` the shim's statistics lines come back too (they turn on per-stage timing,
    which finishes each stage: such a run is not one to time frames by)."""
    w, h = size.split("x")
    command = [build.frame_loop, w, h, str(frames), "--scene", scene]
    command += ["--split"] if split else []
    command += ["--samples", str(samples)] if samples > 1 else []
    if shim_env is None:
        out, _ = run(command, clean_environment(display))
        return json.loads(out.strip().splitlines()[-1])
    env = shim_environment(build, display, shim_env)
    with tempfile.TemporaryDirectory() as tmp:
        if stats:
            env["HDRSHIM_STATS"] = os.path.join(tmp, "stats.jsonl")
        out, err = run(command, env)
        check_tone_mapped(err, size, shim_env, command)
        result = json.loads(out.strip().splitlines()[-1])
        if stats:
            with open(env["HDRSHIM_STATS"]) as f:
                result["stats"] = [json.loads(line) for line in f]
    return result


def pipeline_alone(build, size, frames, bench_args, input_encoding):
    """hdrtm bench's one row for one configuration: the pipeline alone, in a headless
    context, its frame and the copy unit interleaved (tonemap/frame_bench.hpp)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "bench.json")
        command = [build.hdrtm, "bench", "--size", size, "--frames", str(frames),
                   "--input", input_encoding, "--json", path] + list(bench_args)
        run(command, clean_environment())
        with open(path) as f:
            rows = json.load(f)
    if len(rows) != 1:
        fail(f"{' '.join(command)} timed {len(rows)} configurations, not one")
    return rows[0]


def glmark2_fps(build, display, size, scene, shim_env=None):
    """glmark2's frame rate for one scene on a window of `size`."""
    command = ["glmark2", "-s", size, "-b", scene]
    env = clean_environment(display) if shim_env is None else \
        shim_environment(build, display, shim_env)
    out, err = run(command, env)
    if shim_env is not None:
        check_tone_mapped(err + out, size, shim_env, command)
    found = re.findall(r"FPS: (\d+)", out)
    if len(found) != 1:
        fail(f"{' '.join(command)} printed {len(found)} frame rates:\n{out}")
    return float(found[0])
