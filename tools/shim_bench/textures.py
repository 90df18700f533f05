"""shim_bench.py's textures section: what texture packs cost an upload (docs/shim.md, "Texture
packs"). upload_loop uploads RGBA8 textures of one size, each timed by glTexImage2D and
glFinish, without the shim, under it with the texture variables unset (the hooks are not
installed), with HDRSHIM_TEXTURE_PACK on a pack that lacks the texture (each upload hashed and
looked up), with HDRSHIM_TEXTURE_DUMP (hashed, copied and queued for the writer thread, which
runs beside; and, beside it, a plain copy of as many bytes into newly allocated memory, what
the dump's copy costs before any work of the shim's), and with a pack holding the texture (replaced by a float image of its size,
uploaded as RGBA16F); and uploads from a pixel unpack buffer, with the variables unset and with
the pack that lacks the texture (the bytes copied out of the buffer, then hashed). Rows give
the median upload and its milliseconds per MB beyond the shim with the variables unset (for
the buffer's rows, beyond the buffer's row with them unset)."""
import glob
import json
import os
import shutil
import struct
import tempfile

from runs import clean_environment, fail, run

UPLOADS = 40  # each run's uploads; the median of all of them and of the rounds
FRESH = "a copy into newly allocated memory (no GL, no shim)"
PBO = "from a pixel unpack buffer, "
LABELS = ("without the shim", "shim, texture variables unset",
          "HDRSHIM_TEXTURE_PACK, texture not in it", "HDRSHIM_TEXTURE_DUMP", FRESH,
          "HDRSHIM_TEXTURE_PACK, texture replaced", PBO + "shim, texture variables unset",
          PBO + "HDRSHIM_TEXTURE_PACK, texture not in it")


def upload_loop(build, display, size, count, shim_env=None, same=False, mode=None):
    program = os.path.join(build.root, "tools", "shim_bench", "upload_loop")
    if not os.path.exists(program):
        fail(f"{program} is missing: build the target upload_loop first")
    command = [program, str(size), str(count)] + (["--same"] if same else []) + \
        ([mode] if mode else [])
    env = clean_environment(display)
    if shim_env is not None:
        env.update(shim_env, LD_PRELOAD=build.shim)
    out, err = run(command, env)
    if shim_env is not None and "warning" in err:
        fail(f"the shim warned in {' '.join(command)}:\n{err}")
    return json.loads(out.strip().splitlines()[-1])


def write_flat_hdr(path, size, value=2.0):
    """A Radiance picture of one grey value, flat (not run-length encoded) RGBE pixels."""
    exponent = 0
    mantissa = value
    while mantissa >= 1.0:
        mantissa /= 2.0
        exponent += 1
    m = int(mantissa * 256)
    with open(path, "wb") as f:
        f.write(f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {size} +X {size}\n".encode())
        f.write(struct.pack("4B", m, m, m, exponent + 128) * (size * size))


def measure_textures(build, display, size, samples):
    """One round at `size` (a side): the rows above, each a run of UPLOADS uploads."""
    with tempfile.TemporaryDirectory() as tmp:
        miss, hit, dump = (os.path.join(tmp, d) for d in ("miss", "hit", "dump"))
        for d in (miss, hit):
            os.makedirs(d)
        write_flat_hdr(os.path.join(miss, "0000000000000000.hdr"), 1)
        # The --same texture's name, from a dump of it.
        upload_loop(build, display, size, 1, {"HDRSHIM_TEXTURE_DUMP": dump}, same=True)
        names = glob.glob(os.path.join(dump, "*.png"))
        if len(names) != 1:
            fail(f"a dump of one texture wrote {names}")
        write_flat_hdr(os.path.join(hit, os.path.basename(names[0])[:-4] + ".hdr"), size)
        shutil.rmtree(dump)
        rows = [("without the shim", None, False),
                ("shim, texture variables unset", {}, False),
                ("HDRSHIM_TEXTURE_PACK, texture not in it", {"HDRSHIM_TEXTURE_PACK": miss}, False),
                ("HDRSHIM_TEXTURE_DUMP", {"HDRSHIM_TEXTURE_DUMP": dump}, False),
                ("HDRSHIM_TEXTURE_PACK, texture replaced", {"HDRSHIM_TEXTURE_PACK": hit}, True),
                (PBO + "shim, texture variables unset", {}, False),
                (PBO + "HDRSHIM_TEXTURE_PACK, texture not in it", {"HDRSHIM_TEXTURE_PACK": miss},
                 False)]
        for label, env, same in rows:
            r = upload_loop(build, display, size, UPLOADS, env, same,
                            mode="--pbo" if label.startswith(PBO) else None)
            if label == "HDRSHIM_TEXTURE_DUMP":  # what its copy costs alone, beside it
                copies = upload_loop(build, display, size, UPLOADS, mode="--fresh-copies")
                samples.setdefault((size, FRESH), []).extend(copies["samples_ms"])
            samples.setdefault((size, label), []).extend(r["samples_ms"])
            samples[(size, "mb")] = r["mb"]
            if env and "HDRSHIM_TEXTURE_DUMP" in env:
                shutil.rmtree(dump, ignore_errors=True)


def median(values):
    v = sorted(values)
    return v[len(v) // 2]


def texture_table(samples, sizes):
    """Prints the Markdown table; returns its rows."""
    print("| texture | uploads | upload, ms | ms per MB | beyond the shim unset, ms per MB |")
    print("|---|---|--:|--:|--:|")
    rows = []
    for size in sizes:
        mb = samples[(size, "mb")]
        for label in LABELS:
            values = samples[(size, label)]
            ms = median(values)
            pbo = PBO if label.startswith(PBO) else ""
            base = median(samples[(size, pbo + "shim, texture variables unset")])
            beyond = (ms - base) / mb
            rows.append({"size": size, "mb": mb, "row": label, "uploads": len(values),
                         "upload_ms": ms, "ms_per_mb": ms / mb, "beyond_ms_per_mb": beyond})
            relative = "HDRSHIM" in label  # the rows the shim's work adds to
            print(f"| {size}x{size} ({mb:g} MB), {label} | {len(values)} | {ms:.2f} | "
                  f"{ms / mb:.3f} | {f'{beyond:+.3f}' if relative else ''} |")
    return rows
