#!/usr/bin/env python3
"""Runs hdrtm and the real peers (pfstmo_reinhard02, luminance-hdr-cli) on the same images
and reports agreement and run time.

Every input is first cleaned the way both peers need: negative samples set to 0 (both
return an all-NaN image when any pixel's luminance is negative). Agreement is measured by
`hdrtm compare` with hdrtm's result as the reference:
  - pfstmo global (default key 0.18, white = max) against `hdrtm map --zones 0 --white max
    --saturation 1`, on display luminance, over the pixels where pfstmo's output is finite;
  - pfstmo and Luminance HDR local (phi 8, 8 scales 1..43) against `--zones 8 --saturation 1`,
    away from the borders;
  - Luminance HDR's output is clipped to [0, 1], so those comparisons clip both sides.
Run time is of whole processes on the cleaned OpenEXR file, as a user runs them: `hdrtm map
IN.exr -o OUT --zones 8` (its default back end, the fast CPU path, and `--backend
reference`) against `pfsin IN.exr | pfstmo_reinhard02 --scales ... | pfsout OUT`, for .png,
.exr and .pfm outputs, and the same for the global operator (.png); every command once per
round, the rounds interleaved, the median of --repeats rounds.
Writes OUT/results.json and prints Markdown tables.
"""
import argparse
import json
import os
import shutil
import statistics
import struct
import subprocess
import sys
import time

PFSTMO_LOCAL = ["--scales", "--key", "0.18", "--phi", "8", "--range", "8", "--lower", "1", "--upper", "43"]
LHDR_COMMON = ["--tmo", "reinhard02", "--tmoR02Key", "0.18", "--tmoR02Phi", "8", "--ldrTiff", "32b"]
LHDR_LOCAL = ["--tmoR02Scales", "true", "--tmoR02Num", "8", "--tmoR02Low", "1", "--tmoR02High", "43"]


def run(cmd, env=None, shell=False):
    start = time.perf_counter()
    result = subprocess.run(cmd, env=env, shell=shell, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    elapsed = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"compare_peers: command failed ({result.returncode}): {cmd}\n{result.stdout}")
    return elapsed, result.stdout


def best_of(repeats, cmd, **kw):
    return min(run(cmd, **kw)[0] for _ in range(repeats)) * 1000.0


# The whole-process timings: name -> (command, output extension), {in} the cleaned .exr and
# {out} the output file without its extension.
LOCAL_OUTPUTS = ("png", "exr", "pfm")
GLOBAL_FLAGS = ["--zones", "0", "--white", "max", "--saturation", "1"]


def timed_commands(hdrtm, d):
    src = os.path.join(d, "clamped.exr")
    out = lambda name, ext: os.path.join(d, f"t_{name}.{ext}")
    pfs = lambda tmo, dst: {"cmd": sh("pfsin", src) + " | " + sh("pfstmo_reinhard02", *tmo) + " | " + sh("pfsout", dst),
                            "shell": True}
    hd = lambda dst, *flags: {"cmd": [hdrtm, "map", src, "-o", dst, *flags], "shell": False}
    commands = {}
    for ext in LOCAL_OUTPUTS:
        commands[f"pfstmo_local_{ext}"] = pfs(PFSTMO_LOCAL, out("pfstmo_local", ext))
        commands[f"hdrtm_local_{ext}"] = hd(out("hdrtm_local", ext), "--zones", "8")
        commands[f"reference_local_{ext}"] = hd(out("reference_local", ext), "--zones", "8", "--backend", "reference")
    commands["pfstmo_global_png"] = pfs([], out("pfstmo_global", "png"))
    commands["hdrtm_global_png"] = hd(out("hdrtm_global", "png"), *GLOBAL_FLAGS)
    commands["reference_global_png"] = hd(out("reference_global", "png"), *GLOBAL_FLAGS, "--backend", "reference")
    return commands


def whole_process_times(hdrtm, dirs, repeats):
    """Median wall time, ms, of every timed command of every image: each round runs every
    command of every image once, so load that changes over the run touches all alike."""
    commands = {d: timed_commands(hdrtm, d) for d in dirs}
    samples = {d: {name: [] for name in c} for d, c in commands.items()}
    for _ in range(repeats):
        for d, c in commands.items():
            for name, spec in c.items():
                samples[d][name].append(run(spec["cmd"], shell=spec["shell"])[0] * 1000.0)
    return {d: {name: statistics.median(v) for name, v in s.items()} for d, s in samples.items()}


def compare(hdrtm, ref, test, out_json, *flags):
    run([hdrtm, "compare", ref, test, "--json", out_json, *flags])
    with open(out_json) as f:
        return json.load(f)


def map_json(hdrtm, src, dst, report, *flags):
    run([hdrtm, "map", src, "-o", dst, "--json", report, *flags])
    with open(report) as f:
        return json.load(f)


def stats(hdrtm, path, out_json):
    run([hdrtm, "stats", path, "--json", out_json])
    with open(out_json) as f:
        return json.load(f)


def sh(*words):
    return " ".join("'" + w.replace("'", "'\\''") + "'" for w in words)


def peer_image(hdrtm, path, out, repeats, border):
    name = os.path.splitext(os.path.basename(path))[0]
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    f = lambda n: os.path.join(d, n)
    _, text = run([hdrtm, "convert", path, "-o", f("clamped.pfm"), "--clamp-negative"])
    run([hdrtm, "convert", f("clamped.pfm"), "-o", f("clamped.exr")])
    result = {"image": name, "convert": text.strip()}
    result["clamped_stats"] = stats(hdrtm, f("clamped.pfm"), f("clamped_stats.json"))

    # pfstmo, global and local.
    pfs_global = sh("pfsin", f("clamped.pfm")) + " | pfstmo_reinhard02 | " + sh("pfsout", f("pfstmo_global.pfm"))
    pfs_local = (sh("pfsin", f("clamped.pfm")) + " | " + sh("pfstmo_reinhard02", *PFSTMO_LOCAL) + " | " +
                 sh("pfsout", f("pfstmo_local.pfm")))
    pfs_io = sh("pfsin", f("clamped.pfm")) + " | " + sh("pfsout", f("pfs_io.pfm"))
    run(pfs_global, shell=True)
    run(pfs_local, shell=True)
    result["pfs_io_ms"] = best_of(repeats, pfs_io, shell=True)

    # hdrtm, same settings (the fast default); time_ms is the tone mapping alone, without file
    # I/O: the median of the repeats, of the fast path and of the reference.
    local_flags = ["--zones", "8", "--saturation", "1"]
    g = map_json(hdrtm, f("clamped.pfm"), f("hdrtm_global.pfm"), f("hdrtm_global.json"), *GLOBAL_FLAGS)
    l = map_json(hdrtm, f("clamped.pfm"), f("hdrtm_local.pfm"), f("hdrtm_local.json"), *local_flags)
    operator_ms = lambda first, flags: statistics.median(
        [first] + [map_json(hdrtm, f("clamped.pfm"), f("t.pfm"), f("t.json"), *flags)["time_ms"] for _ in range(repeats - 1)])
    result["hdrtm_global_ms"] = operator_ms(g["time_ms"], GLOBAL_FLAGS)
    result["hdrtm_local_ms"] = operator_ms(l["time_ms"], local_flags)
    ref_flags = lambda flags: [*flags, "--backend", "reference"]
    result["reference_global_ms"] = operator_ms(
        map_json(hdrtm, f("clamped.pfm"), f("t.pfm"), f("t.json"), *ref_flags(GLOBAL_FLAGS))["time_ms"], ref_flags(GLOBAL_FLAGS))
    result["reference_local_ms"] = operator_ms(
        map_json(hdrtm, f("clamped.pfm"), f("t.pfm"), f("t.json"), *ref_flags(local_flags))["time_ms"], ref_flags(local_flags))
    result["hdrtm_local_zone_counts"] = l["frames"][0].get("zone_counts")

    # pfstmo on the raw image (negative pixels present): how much of its output is NaN.
    run(sh("pfsin", path) + " | pfstmo_reinhard02 | " + sh("pfsout", f("pfstmo_raw.pfm")), shell=True)
    raw = stats(hdrtm, f("pfstmo_raw.pfm"), f("pfstmo_raw_stats.json"))
    result["pfstmo_raw_nan_fraction"] = raw["nan_pixels"] / (raw["width"] * raw["height"])
    result["pfstmo_global_nan_pixels"] = stats(hdrtm, f("pfstmo_global.pfm"), f("pfstmo_global_stats.json"))["nan_pixels"]

    result["local_vs_global"] = compare(hdrtm, f("hdrtm_local.pfm"), f("hdrtm_global_inf.pfm"), f("cmp_local_global.json"),
                                        "--luminance", "--border", str(border)) if map_json(
        hdrtm, f("clamped.pfm"), f("hdrtm_global_inf.pfm"), f("t.json"), "--zones", "0", "--saturation", "1") else None
    result["pfstmo_global"] = compare(hdrtm, f("hdrtm_global.pfm"), f("pfstmo_global.pfm"), f("cmp_pfstmo_global.json"), "--luminance")
    result["pfstmo_local"] = compare(hdrtm, f("hdrtm_local.pfm"), f("pfstmo_local.pfm"), f("cmp_pfstmo_local.json"),
                                     "--luminance", "--border", str(border))
    # How far the peer's local result is from our global one: the size of the local effect
    # as the peer sees it, the yardstick for the agreement above.
    result["pfstmo_local_vs_global"] = compare(hdrtm, f("hdrtm_global_inf.pfm"), f("pfstmo_local.pfm"),
                                               f("cmp_pfstmo_local_global.json"), "--luminance", "--border", str(border))

    # Luminance HDR (Qt, headless); its float TIFF is linear and clipped to [0, 1].
    if shutil.which("luminance-hdr-cli"):
        env = dict(os.environ, QT_QPA_PLATFORM="offscreen", OMP_NUM_THREADS="1")
        lhdr = ["luminance-hdr-cli", "-l", f("clamped.exr"), *LHDR_COMMON]
        result["lhdr_global_ms"] = best_of(1, lhdr + ["--tmoR02Scales", "false", "-o", f("lhdr_global.tif")], env=env)
        result["lhdr_local_ms"] = best_of(1, lhdr + LHDR_LOCAL + ["-o", f("lhdr_local.tif")], env=env)
        result["lhdr_global"] = compare(hdrtm, f("hdrtm_global.pfm"), f("lhdr_global.tif"), f("cmp_lhdr_global.json"), "--clip")
        result["lhdr_local"] = compare(hdrtm, f("hdrtm_local.pfm"), f("lhdr_local.tif"), f("cmp_lhdr_local.json"),
                                       "--clip", "--luminance", "--border", str(border))
        result["lhdr_local_vs_global"] = compare(hdrtm, f("hdrtm_global_inf.pfm"), f("lhdr_local.tif"),
                                                 f("cmp_lhdr_local_global.json"), "--clip", "--luminance", "--border", str(border))
        run(lhdr + LHDR_LOCAL + ["-o", f("lhdr_local_again.tif")], env=env)
        result["lhdr_local_repeat"] = compare(hdrtm, f("lhdr_local.tif"), f("lhdr_local_again.tif"), f("cmp_lhdr_repeat.json"),
                                              "--luminance", "--border", str(border))
        # The two peers' local operators against each other (same pyramid code).
        result["lhdr_vs_pfstmo_local"] = compare(hdrtm, f("pfstmo_local.pfm"), f("lhdr_local.tif"), f("cmp_lhdr_pfstmo.json"),
                                                 "--clip", "--luminance", "--border", str(border))
    return result


def constant_probe(hdrtm, out):
    """A constant 1024x512 image of 1: every correct local operator gives L / (1 + L) with
    L = 0.18 / (1 + delta), delta = 1e-5 (Eq. 1, 2)."""
    d = os.path.join(out, "constant")
    os.makedirs(d, exist_ok=True)
    f = lambda n: os.path.join(d, n)
    w, h = 1024, 512
    with open(f("constant.pfm"), "wb") as pfm:
        pfm.write(b"PF\n%d %d\n-1.0\n" % (w, h) + struct.pack("<f", 1.0) * (w * h * 3))
    run([hdrtm, "convert", f("constant.pfm"), "-o", f("constant.exr")])
    run([hdrtm, "map", f("constant.pfm"), "-o", f("hdrtm.pfm"), "--zones", "8", "--saturation", "1"])
    run(sh("pfsin", f("constant.pfm")) + " | " + sh("pfstmo_reinhard02", *PFSTMO_LOCAL) + " | " + sh("pfsout", f("pfstmo.pfm")), shell=True)
    scaled = 0.18 / (1 + 1e-5)
    probe = {"expected": scaled / (1 + scaled)}
    outputs = {"hdrtm": f("hdrtm.pfm"), "pfstmo": f("pfstmo.pfm")}
    if shutil.which("luminance-hdr-cli"):
        env = dict(os.environ, QT_QPA_PLATFORM="offscreen", OMP_NUM_THREADS="1")
        run(["luminance-hdr-cli", "-l", f("constant.exr"), *LHDR_COMMON, *LHDR_LOCAL, "-o", f("lhdr.tif")], env=env)
        outputs["lhdr"] = f("lhdr.tif")
    for name, path in outputs.items():
        s = stats(hdrtm, path, f(name + ".json"))
        probe[name] = {"min": s["min_luminance"], "max": s["max_luminance"], "log_average": s["log_average"]}
    return probe


def table(results):
    pct = lambda c: f"{c['rms_percent']:.4f} ({c['mean_percent']:.4f})"
    db = lambda v: "inf" if v is None else f"{v:.1f}"
    loc = lambda c: f"{c['mean_percent']:.2f} / {db(c['psnr_db'])}" if c else "n/a"
    out = ["Agreement with pfstmo_reinhard02 (display luminance; local: 128 px borders left out):", "",
           "| image | global: RMS % (mean %) | pfstmo NaN pixels (zero-luminance pixels) | pfstmo on the raw image: NaN pixels | "
           "local 8 zones vs pfstmo local: mean % / PSNR dB | our global vs pfstmo local: mean % / PSNR dB |",
           "| --- | --- | --- | --- | --- | --- |"]
    for r in results:
        out.append(f"| {r['image']} | {pct(r['pfstmo_global'])} | {r['pfstmo_global_nan_pixels']} ({r['clamped_stats']['zero_luminance_pixels']}) "
                   f"| {100 * r['pfstmo_raw_nan_fraction']:.0f} % | {loc(r['pfstmo_local'])} | {loc(r['pfstmo_local_vs_global'])} |")
    if all("lhdr_global" in r for r in results):
        out += ["", "Agreement with luminance-hdr-cli (both clipped to [0, 1]; local: 128 px borders left out):", "",
                "| image | global: RMS % (mean %) | local 8 zones vs LHDR local: mean % / PSNR dB | our global vs LHDR local | "
                "pfstmo local vs LHDR local | LHDR local, run vs rerun |",
                "| --- | --- | --- | --- | --- | --- |"]
        for r in results:
            out.append(f"| {r['image']} | {pct(r['lhdr_global'])} | {loc(r['lhdr_local'])} | {loc(r['lhdr_local_vs_global'])} "
                       f"| {loc(r['lhdr_vs_pfstmo_local'])} | {loc(r['lhdr_local_repeat'])} |")
    w = lambda r, name: r["wall_ms"][name]
    out += ["", "Whole process, ms (median of the interleaved rounds; fast = `hdrtm map` as it runs by default, "
            "reference = `--backend reference`; pfstmo = pfsin | pfstmo_reinhard02 | pfsout; all read the cleaned .exr; "
            "ratio = pfstmo's time / hdrtm's):", "",
            "| image | output | pfstmo local | hdrtm 8 zones, fast | hdrtm 8 zones, reference | ratio fast | ratio reference |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        for ext in LOCAL_OUTPUTS:
            p, fa, re = w(r, f"pfstmo_local_{ext}"), w(r, f"hdrtm_local_{ext}"), w(r, f"reference_local_{ext}")
            out.append(f"| {r['image']} | .{ext} | {p:.0f} | {fa:.0f} | {re:.0f} | {p / fa:.1f} | {p / re:.1f} |")
    out += ["", "| image | pfstmo global .png | hdrtm global .png, fast | reference | ratio fast | ratio reference | "
            "pfs I/O alone (.pfm in and out) | Luminance HDR global / local |",
            "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        lhdr = f"{r['lhdr_global_ms']:.0f} / {r['lhdr_local_ms']:.0f}" if "lhdr_global_ms" in r else "n/a"
        p, fa, re = w(r, "pfstmo_global_png"), w(r, "hdrtm_global_png"), w(r, "reference_global_png")
        out.append(f"| {r['image']} | {p:.0f} | {fa:.0f} | {re:.0f} | {p / fa:.1f} | {p / re:.1f} | {r['pfs_io_ms']:.0f} | {lhdr} |")
    out += ["", "hdrtm's own time_ms (tone mapping without file I/O, .pfm input, median of the repeats), ms:", "",
            "| image | global: fast / reference | 8 zones: fast / reference |", "| --- | --- | --- |"]
    for r in results:
        out.append(f"| {r['image']} | {r['hdrtm_global_ms']:.0f} / {r['reference_global_ms']:.0f} "
                   f"| {r['hdrtm_local_ms']:.0f} / {r['reference_local_ms']:.0f} |")
    return "\n".join(out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("images", nargs="+")
    p.add_argument("--hdrtm", required=True, help="path of the hdrtm binary")
    p.add_argument("--out", required=True, help="folder for the outputs and results.json")
    p.add_argument("--repeats", type=int, default=3, help="timing rounds; the median is kept")
    p.add_argument("--border", type=int, default=128,
                   help="pixels left out at each edge for local operators (the peers' pyramid pads to 2^7 px)")
    a = p.parse_args()
    for tool in ("pfsin", "pfsout", "pfstmo_reinhard02"):
        if not shutil.which(tool):
            sys.exit(f"compare_peers: {tool} not found (Debian packages pfstools, pfstmo)")
    os.makedirs(a.out, exist_ok=True)
    results = [peer_image(a.hdrtm, img, a.out, a.repeats, a.border) for img in a.images]
    dirs = [os.path.join(a.out, r["image"]) for r in results]
    for r, times in zip(results, whole_process_times(a.hdrtm, dirs, a.repeats).values()):
        r["wall_ms"] = times
    probe = constant_probe(a.hdrtm, a.out)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    with open(os.path.join(a.out, "constant.json"), "w") as f:
        json.dump(probe, f, indent=2)
    print(table(results))
    print("\nA constant 1024x512 image through the local operator (8 scales, phi 8); every correct "
          f"implementation gives {probe['expected']:.4f} everywhere:\n")
    print("| implementation | min | max |\n| --- | --- | --- |")
    for name in ("hdrtm", "pfstmo", "lhdr"):
        if name in probe:
            print(f"| {name} | {probe[name]['min']:.4f} | {probe[name]['max']:.4f} |")


if __name__ == "__main__":
    main()
