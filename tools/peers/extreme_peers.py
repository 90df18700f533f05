#!/usr/bin/python3
"""The extreme inputs of docs/stability.md through hdrtm (its fast CPU default, the reference
and the GPU) and two peers:
pfstmo_reinhard02 (pfstools) and OpenCV's Reinhard operator (cv2.createTonemapReinhard, the
2005 variant). For each input and tool: the linear output's NaN, infinite and negative samples (undefined
on a display) and its peak (a display clips values above 1).
Prints a Markdown table; --json writes the numbers. Run with Debian's python3 (python3-opencv).

  extreme_peers.py --hdrtm build/tools/hdrtm/hdrtm [--out DIR] [--json FILE]
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile

import numpy as np

try:
    import cv2
except ImportError:  # pragma: no cover - reported in the table
    cv2 = None


# hdrtm's columns: the fast CPU path (the default), global and 8 zones, the reference, the GPU.
HDRTM_TOOLS = (("hdrtm", ""), ("hdrtm 8 zones", "--zones 8"), ("hdrtm reference", "--backend reference"),
               ("hdrtm reference 8 zones", "--backend reference --zones 8"), ("hdrtm gpu", "--backend gpu"),
               ("hdrtm gpu 8 zones", "--backend gpu --zones 8"))


def cases():
    """name -> float32 RGB image (rows top-down), the same cases as the C++ stability suite."""
    f = np.float32
    out = {}
    out["all black"] = np.zeros((48, 64, 3), f)
    img = np.full((48, 64, 3), 0.01, f)
    img[30, 20] = 1e30
    out["one 1e30 pixel in a dim image"] = img
    img = np.full((48, 64, 3), 0.5, f)
    k = (np.arange(48)[:, None, None] * 3 + np.arange(64)[None, :, None] * 7 + np.arange(3)) % 11
    img[k == 0], img[k == 1], img[k == 2] = np.nan, np.inf, -np.inf
    out["NaN and infinities"] = img
    img = np.full((48, 64, 3), 0.2, f)
    img[::3, ::2] = -100.0
    out["negative values"] = img
    img = np.full((48, 64, 3), 0.1, f)
    img[:, 1::2] = np.finfo(f).tiny / 1000
    out["denormals"] = img
    img = np.ones((48, 64, 3), f)
    img[:, 32:] = 10.0 ** (5 + np.arange(32) % 5)[None, :, None]
    out["above the fp16 range"] = img
    out["1x1"] = np.full((1, 1, 3), 3.0, f)
    out["1xN"] = (0.01 * (1 + np.arange(257, dtype=f)))[:, None, None] * np.ones((1, 1, 3), f)
    out["Nx1"] = (0.01 * (1 + np.arange(257, dtype=f)))[None, :, None] * np.ones((1, 1, 3), f)
    out["constant"] = np.full((48, 64, 3), 5.0, f)
    x = np.arange(1200, dtype=np.float64)
    out["ramp over 12 orders"] = np.repeat((10.0 ** (x / 100 - 6))[None, :, None], 4, 0).repeat(3, 2).astype(f)
    y, x = np.mgrid[0:64, 0:64]
    out["1e-6/1e6 checkerboard"] = np.where(((x + y) % 2)[..., None] == 1, 1e6, 1e-6).astype(f).repeat(3, 2)
    return out


def write_pfm(path, img):
    h, w, _ = img.shape
    with open(path, "wb") as out:
        out.write(f"PF\n{w} {h}\n-1.0\n".encode())
        out.write(np.ascontiguousarray(img[::-1], dtype="<f4").tobytes())  # PFM rows bottom-up


def read_pfm(path):
    with open(path, "rb") as f:
        magic = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if magic == b"PF" else 1
    return data[: w * h * channels].reshape(h, w, channels)[::-1]


def verdict(img):
    """What the output holds: 'ok' or its problems."""
    if img is None:
        return {"text": "failed", "defined": False, "nan": None}
    nan = int(np.isnan(img).sum())
    inf = int(np.isinf(img).sum())
    finite = img[np.isfinite(img)]
    low = float(finite.min()) if finite.size else 0.0
    high = float(finite.max()) if finite.size else 0.0
    problems = []
    if nan:
        problems.append(f"{nan} NaN")
    if inf:
        problems.append(f"{inf} Inf")
    if low < 0:
        problems.append(f"min {low:.3g}")
    text = ", ".join(problems) if problems else "ok"
    if high > 1.0 + 1e-6:  # linear output above 1: a display clips it, nothing is undefined
        text += f" (peak {high:.3g}, clipped)"
    return {"text": text, "defined": not problems, "nan": nan, "inf": inf, "min": low,
            "max": high}


def run(cmd):
    return subprocess.run(cmd, shell=True, capture_output=True, text=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hdrtm", required=True)
    parser.add_argument("--out")
    parser.add_argument("--json")
    args = parser.parse_args()
    work = args.out or tempfile.mkdtemp(prefix="extreme-peers-")
    os.makedirs(work, exist_ok=True)
    rows = []
    for name, img in cases().items():
        slug = "".join(c if c.isalnum() else "_" for c in name)
        src = os.path.join(work, slug + ".pfm")
        write_pfm(src, img)
        row = {"input": name}
        for tool, flags in HDRTM_TOOLS:
            dst = os.path.join(work, slug + "_" + tool.replace(" ", "_") + ".pfm")
            r = run(f"{shlex.quote(args.hdrtm)} map {shlex.quote(src)} -o {shlex.quote(dst)} {flags}")
            row[tool] = verdict(read_pfm(dst) if r.returncode == 0 else None)
        dst = os.path.join(work, slug + "_pfstmo.pfm")
        r = run(f"pfsin {shlex.quote(src)} | pfstmo_reinhard02 | pfsout {shlex.quote(dst)}")
        row["pfstmo_reinhard02"] = verdict(read_pfm(dst) if r.returncode == 0 and os.path.exists(dst) else None)
        if cv2 is None:
            row["OpenCV Reinhard"] = {"text": "OpenCV missing", "defined": False, "nan": None}
        else:
            try:
                bgr = np.ascontiguousarray(img[..., ::-1])
                row["OpenCV Reinhard"] = verdict(cv2.createTonemapReinhard(1.0).process(bgr))
            except cv2.error as e:
                row["OpenCV Reinhard"] = {"text": "error: " + str(e).splitlines()[-1][:40],
                                          "defined": False, "nan": None}
        rows.append(row)
    ours = [tool for tool, _ in HDRTM_TOOLS]
    tools = ours + ["pfstmo_reinhard02", "OpenCV Reinhard"]
    print("| input | " + " | ".join(tools) + " |")
    print("| --- |" + " --- |" * len(tools))
    for row in rows:
        print(f"| {row['input']} | " + " | ".join(row[t]["text"] for t in tools) + " |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
    # Ours must be defined (finite, non-negative) on every input; the peers are reported as
    # they are.
    bad = [r["input"] for r in rows for t in ours if not r[t]["defined"]]
    if bad:
        sys.exit("extreme_peers: hdrtm output not defined for: " + ", ".join(sorted(set(bad))))


if __name__ == "__main__":
    main()
