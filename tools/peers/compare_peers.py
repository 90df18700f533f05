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
Writes OUT/results.json and prints a Markdown table.
"""
import argparse
import json
import os
import shutil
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
    result["pfstmo_global_ms"] = best_of(repeats, pfs_global, shell=True)
    result["pfstmo_local_ms"] = best_of(repeats, pfs_local, shell=True)
    result["pfs_io_ms"] = best_of(repeats, pfs_io, shell=True)

    # hdrtm, same settings; time_ms is the tone mapping alone, *_wall_ms the whole command.
    global_flags = ["--zones", "0", "--white", "max", "--saturation", "1"]
    local_flags = ["--zones", "8", "--saturation", "1"]
    g = map_json(hdrtm, f("clamped.pfm"), f("hdrtm_global.pfm"), f("hdrtm_global.json"), *global_flags)
    l = map_json(hdrtm, f("clamped.pfm"), f("hdrtm_local.pfm"), f("hdrtm_local.json"), *local_flags)
    result["hdrtm_global_ms"] = min([g["time_ms"]] + [map_json(hdrtm, f("clamped.pfm"), f("hdrtm_global.pfm"), f("t.json"), *global_flags)["time_ms"] for _ in range(repeats - 1)])
    result["hdrtm_local_ms"] = min([l["time_ms"]] + [map_json(hdrtm, f("clamped.pfm"), f("hdrtm_local.pfm"), f("t.json"), *local_flags)["time_ms"] for _ in range(repeats - 1)])
    result["hdrtm_global_wall_ms"] = best_of(repeats, [hdrtm, "map", f("clamped.pfm"), "-o", f("w.pfm"), *global_flags])
    result["hdrtm_local_wall_ms"] = best_of(repeats, [hdrtm, "map", f("clamped.pfm"), "-o", f("w.pfm"), *local_flags])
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
    out += ["", "Run time, ms (best of the repeats; operator = hdrtm's own time_ms without file I/O, "
            "command = the whole process with reading and writing):", "",
            "| image | hdrtm global: operator / command | pfstmo global: command (pfs I/O alone) | "
            "hdrtm 8 zones: operator / command | pfstmo local: command | Luminance HDR global / local: command |",
            "| --- | --- | --- | --- | --- | --- |"]
    for r in results:
        lhdr = f"{r['lhdr_global_ms']:.0f} / {r['lhdr_local_ms']:.0f}" if "lhdr_global_ms" in r else "n/a"
        out.append(f"| {r['image']} | {r['hdrtm_global_ms']:.0f} / {r['hdrtm_global_wall_ms']:.0f} | {r['pfstmo_global_ms']:.0f} ({r['pfs_io_ms']:.0f}) "
                   f"| {r['hdrtm_local_ms']:.0f} / {r['hdrtm_local_wall_ms']:.0f} | {r['pfstmo_local_ms']:.0f} | {lhdr} |")
    return "\n".join(out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("images", nargs="+")
    p.add_argument("--hdrtm", required=True, help="path of the hdrtm binary")
    p.add_argument("--out", required=True, help="folder for the outputs and results.json")
    p.add_argument("--repeats", type=int, default=3, help="timing runs; the best is kept")
    p.add_argument("--border", type=int, default=128,
                   help="pixels left out at each edge for local operators (the peers' pyramid pads to 2^7 px)")
    a = p.parse_args()
    for tool in ("pfsin", "pfsout", "pfstmo_reinhard02"):
        if not shutil.which(tool):
            sys.exit(f"compare_peers: {tool} not found (Debian packages pfstools, pfstmo)")
    os.makedirs(a.out, exist_ok=True)
    results = [peer_image(a.hdrtm, img, a.out, a.repeats, a.border) for img in a.images]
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
