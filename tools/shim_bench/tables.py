"""What shim_bench.py times (the configurations) and the Markdown tables it prints from the
samples: each table row holds the medians over the rounds of one key's samples."""
import statistics
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Config:
    name: str
    env: tuple  # the shim's variables, (name, value) pairs
    scene: str  # frame_loop's and hdrtm bench's frame
    frames: int  # frame_loop's timed frames
    bench_frames: int  # hdrtm bench's
    bench_args: tuple = field(default=())
    heavy: bool = False  # timed in the heavy rounds only

    @property
    def env_dict(self):
        return dict(self.env)


ZONE_ARGS = ("--precision", "fp16")  # the shim's default precision
GLOBAL = Config("global", (("HDRSHIM_ZONES", "0"),), "hdr", 12, 8, ("--zones", "0"))
PYRAMID = Config("8 zones, pyramid", (("HDRSHIM_ZONES", "8"), ("HDRSHIM_BLUR", "pyramid")), "hdr",
                 3, 2, ("--zones", "8", "--blur", "pyramid") + ZONE_ARGS, heavy=True)
CONFIGS = [
    GLOBAL,
    # A flat frame settles every block: auto leaves the local operator out.
    Config("zones auto, flat frame", (("HDRSHIM_ZONES", "auto"), ("HDRSHIM_BLUR", "multiscale")),
           "flat", 12, 8, ("--zones", "auto", "--blur", "multiscale", "--scene", "flat") + ZONE_ARGS),
    # The fast 8-zone blur, and the pyramid (exact costs ~7 times the multiscale one: hdrtm bench).
    Config("8 zones, multiscale", (("HDRSHIM_ZONES", "8"), ("HDRSHIM_BLUR", "multiscale")), "hdr",
           4, 3, ("--zones", "8", "--blur", "multiscale") + ZONE_ARGS, heavy=True),
    PYRAMID,
]
# (label, the shim's variables, hdrtm bench --input): frame_loop never enables
# GL_FRAMEBUFFER_SRGB, so it writes sRGB-encoded display values, decoded first. The rows pin
# HDRSHIM_INPUT=srgb: HDRSHIM_INPUT=auto would also expand them (one pass more, "8-bit
# programs" in docs/shim.md), and issue 13's targets are of the decoded frame.
SRGB = (("HDRSHIM_INPUT", "srgb"),)
INPUTS = [("sRGB-encoded", SRGB, "srgb"), ("linear", (("HDRSHIM_INPUT", "linear"),), "linear")]
GLMARK2_SCENES = ["build", "texture", "shading:shading=phong", "bump:bump-render=normals"]
TARGETS = {"1280x720": None, "1920x1080": None}  # the sizes of issue 13's targets
SHIM_TARGET, ALONE_TARGET = 3.5, 2.5  # copies, global operator


def median(values):
    return statistics.median(values) if values else float("nan")


def pixels(size):
    w, h = size.split("x")
    return int(w) * int(h)


def in_copies(plain, shim):
    """The shim's added ms of one round, the unit (the median of both runs' copies) and the
    added ms in it."""
    copy = median(plain["copy_samples_ms"] + shim["copy_samples_ms"])
    added = shim["frame_ms"] - plain["frame_ms"]
    return added, copy, added / copy


def summary(rounds):
    """Medians over the rounds of what each round's dict holds, and the copies' range."""
    out = {k: median([r[k] for r in rounds]) for k in rounds[0]}
    if "copies" in rounds[0]:
        out["copies_range"] = [min(r["copies"] for r in rounds), max(r["copies"] for r in rounds)]
    out["rounds"] = rounds
    return out


def cost_table(samples, sizes):
    rows = [{"size": k[0], "config": k[1], "input": k[2], **summary(v)}
            for k, v in samples.items() if k[0] in sizes]
    order = {c.name: i for i, c in enumerate(CONFIGS)}
    rows.sort(key=lambda r: (sizes.index(r["size"]), order[r["config"]],
                             r["input"] != INPUTS[0][0]))
    print("| size | shim | input | frame without (ms) | frame with (ms) | added (ms) | copy (ms) "
          "| added in copies (range) | pipeline alone (ms) | pipeline alone (copies) "
          "| frame rate with / without |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        lo, hi = r["copies_range"]
        spread = f" ({lo:.2f}–{hi:.2f})" if len(r["rounds"]) > 1 else ""
        print(f"| {r['size']} | {r['config']} | {r['input']} | {r['without_ms']:.2f} | "
              f"{r['with_ms']:.2f} | {r['added_ms']:.2f} | {r['copy_ms']:.2f} | "
              f"{r['copies']:.2f}{spread} | {r['alone_ms']:.2f} | {r['alone_copies']:.2f} | "
              f"{r['fps_ratio']:.3f} |")
    return rows


def targets(cost_rows):
    """Issue 13's targets for the global operator, against this run's medians."""
    verdicts = []
    for r in cost_rows:
        if r["config"] != "global" or r["size"] not in TARGETS:
            continue
        lines = [(f"inside the shim ({r['input']} input)", r["copies"], SHIM_TARGET)]
        if r["input"] == INPUTS[0][0]:
            lines.append(("pipeline alone (hdrtm bench --input srgb)", r["alone_copies"],
                          ALONE_TARGET))
        for what, copies, target in lines:
            met = "met" if copies <= target else "not met"
            verdicts.append({"size": r["size"], "what": what, "copies": copies,
                             "target": target, "met": copies <= target})
            print(f"- global, {r['size']}, {what}: {copies:.2f} copies, target ≤ {target}: "
                  f"{met}")
    return verdicts


def where_table(samples, switches):
    rows = [{"size": size, **summary(v), "switch_ms": switches.get(size, float("nan"))}
            for size, v in samples.items()]
    print("| size | added (ms) | pipeline alone (ms) | beyond the pipeline (ms, copies) | "
          "program's draw into the float buffer (ms) | frame boundary beyond the pipeline (ms) "
          "| context switches, shim's clock (ms) | hooks, HDRSHIM=0 (ms) | dither (ms) | "
          "4x MSAA resolve (ms) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['size']} | {r['added_ms']:.2f} | {r['alone_ms']:.2f} | "
              f"{r['beyond_ms']:.2f} ({r['beyond_copies']:.2f}) | {r['draw_ms']:.2f} | "
              f"{r['boundary_beyond_ms']:.2f} | {r['switch_ms']:.2f} | {r['hooks_ms']:.2f} | "
              f"{r['dither_ms']:.2f} | {r['resolve_ms']:.2f} |")
    return rows


def side_by_side_table(samples, keys, heading_a, heading_b, added):
    """The rows of two runs timed side by side (side_by_side in shim_bench.py), their frame
    ms under `keys`: each frame's ms, the difference, the copy and the difference in copies."""
    rows = [{"size": size, **summary(v)} for size, v in samples.items()]
    print(f"| size | {heading_a} (ms) | {heading_b} (ms) | {added} (ms) | copy (ms) "
          f"| {added} in copies (range) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        lo, hi = r["copies_range"]
        spread = f" ({lo:.2f}–{hi:.2f})" if len(r["rounds"]) > 1 else ""
        print(f"| {r['size']} | {r[keys[0]]:.2f} | {r[keys[1]]:.2f} | {r['added_ms']:.2f} | "
              f"{r['copy_ms']:.2f} | {r['copies']:.2f}{spread} |")
    return rows


def hud_table(samples):
    return side_by_side_table(samples, ("shim_ms", "hud_ms"), "frame with the shim, global",
                              "with HDRSHIM_HUD=1", "HUD")


def controls_table(samples, primitives):
    rows = side_by_side_table(samples, ("off_ms", "on_ms"), "keys and reload off", "both on",
                              "added")
    keymap = median([p["keymap_us"] for p in primitives])
    inotify = median([p["inotify_us"] for p in primitives])
    print(f"\nTheir primitives alone (controls_cost, medians of {len(primitives)} runs of "
          f"{primitives[0]['calls']} calls): an XQueryKeymap round trip {keymap:.1f} µs (the "
          f"keys, at most one every 10 ms), an empty inotify read {inotify:.2f} µs (live reload, "
          f"one a frame).")
    return {"rows": rows, "keymap_us": keymap, "inotify_us": inotify, "primitives": primitives}


def fps_table(glmark2_samples, cost_samples, sizes):
    rows = [{"program": k[0], "size": k[1], **summary(v)} for k, v in glmark2_samples.items()]
    for config in CONFIGS:  # frame_loop's, from its cost runs, sRGB-encoded input
        for size in sizes:
            v = cost_samples.get((size, config.name, INPUTS[0][0]))
            if v:
                s = summary(v)
                rows.append({"program": f"frame_loop, {config.name}", "size": size,
                             "fps_without": 1000 / s["without_ms"],
                             "fps_with": 1000 / s["with_ms"], "ratio": s["fps_ratio"],
                             "rounds": v})
    rows.sort(key=lambda r: sizes.index(r["size"]))
    print("| program (shim: HDRSHIM_ZONES=0 unless named) | size | FPS without | FPS with "
          "| with / without |")
    print("| --- | --- | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['program']} | {r['size']} | {r['fps_without']:.1f} | {r['fps_with']:.1f} "
              f"| {r['ratio']:.3f} |")
    return rows


def linear_fit(points):
    """Least squares y = a + b x over (x, y) points: (a, b)."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    b = sum((x - mx) * (y - my) for x, y in points) / sxx
    return my - b * mx, b


def scaling_table(cost_samples, sizes):
    rows, fits = [], {}
    for config in (GLOBAL, PYRAMID):
        mine = []
        for size in sizes:
            v = cost_samples.get((size, config.name, INPUTS[0][0]))
            if v:
                mpx = pixels(size) / 1e6
                mine.append({"config": config.name, "size": size, "mpx": mpx, **summary(v)})
        if len(mine) < 2:
            continue
        fit = {}
        for what in ("added_ms", "alone_ms"):
            a, b = linear_fit([(r["mpx"], r[what]) for r in mine])
            fit[what] = {"fixed_ms": a, "ms_per_mpx": b}
        for r in mine:
            f = fit["added_ms"]
            r["residual_percent"] = 100 * (r["added_ms"] - (f["fixed_ms"] + f["ms_per_mpx"] *
                                                             r["mpx"])) / r["added_ms"]
        fits[config.name] = fit
        rows += mine
    print("| shim | size | Mpx | added (ms) | added ms / Mpx | added in copies | copy ms / Mpx | "
          "pipeline alone ms / Mpx | added, off the line |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r['config']} | {r['size']} | {r['mpx']:.2f} | {r['added_ms']:.2f} | "
              f"{r['added_ms'] / r['mpx']:.2f} | {r['copies']:.2f} | "
              f"{r['copy_ms'] / r['mpx']:.2f} | {r['alone_ms'] / r['mpx']:.2f} | "
              f"{r['residual_percent']:+.1f} % |")
    print()
    for name, fit in fits.items():
        a, b = fit["added_ms"]["fixed_ms"], fit["added_ms"]["ms_per_mpx"]
        aa, ab = fit["alone_ms"]["fixed_ms"], fit["alone_ms"]["ms_per_mpx"]
        mine = [r for r in rows if r["config"] == name]
        first, last = mine[0], mine[-1]
        per_mpx = [r["added_ms"] / r["mpx"] for r in (first, last)]
        fit["per_mpx_ratio"] = per_mpx[1] / per_mpx[0]
        fit["copies_ratio"] = last["copies"] / first["copies"]
        print(f"- {name}: added ms = {a:.2f} + {b:.2f} × Mpx, pipeline alone ms = {aa:.2f} + "
              f"{ab:.2f} × Mpx (least squares); from {first['size']} to {last['size']} "
              f"({last['mpx'] / first['mpx']:.1f}× the pixels) the added ms per Mpx change "
              f"{fit['per_mpx_ratio']:.2f}×, the added copies {fit['copies_ratio']:.2f}× "
              "(1.00: linear)")
    return {"rows": rows, "fits": fits}
