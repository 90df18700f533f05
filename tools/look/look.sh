#!/bin/sh
# What 8-bit programs look like under the shim's choices for 8-bit input (docs/shim.md,
# "8-bit programs"): captures frames of Debian's es2gears_x11, glxgears and glmark2 scenes
# under the shim on a private Xvfb, then prints `hdrtm look`'s table for them and the test
# images, and writes the before/after pictures.
#   tools/look/look.sh BUILD_DIR [PICTURES_DIR]
# BUILD_DIR holds hdrtm and libhdrshim.so; PICTURES_DIR (docs/images/look for the docs) gets
# one PNG per frame: the program's own picture, today's default, the chosen configuration.
set -eu
build=$(cd "$1" && pwd)
pictures=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
shim=$(find "$build" -name libhdrshim.so -path '*lib*' | head -n 1)
hdrtm="$build/tools/hdrtm/hdrtm"
[ -n "$shim" ] && [ -x "$hdrtm" ] || { echo "look.sh: build hdrtm and libhdrshim.so in $build" >&2; exit 1; }
work=$(mktemp -d)
trap 'sh "$repo/tests/interpose/xvfb.sh" stop "$work/x"; rm -rf "$work"' EXIT
sh "$repo/tests/interpose/xvfb.sh" start "$work/x"
display=":$(cat "$work/x.display")"

# One program under the shim until it has drawn frame FRAME (captured), then stopped.
# The capture's input is what the program drew: its 8-bit display values.
capture() {
  name=$1 frame=$2
  shift 2
  dir="$work/$name"
  env DISPLAY="$display" LD_PRELOAD="$shim" HDRSHIM_CAPTURE_DIR="$dir" \
    HDRSHIM_CAPTURE_FRAMES="$frame" HDRSHIM_INPUT=srgb HDRSHIM_DT=0.016 "$@" \
    >"$work/$name.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    ls "$dir"/*-frame$(printf %06d "$frame")-input.exr >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  f=$(ls "$dir"/*-frame$(printf %06d "$frame")-input.exr 2>/dev/null | head -n 1)
  [ -n "$f" ] || { echo "look.sh: $name drew no frame $frame; its log:" >&2; cat "$work/$name.log" >&2; exit 1; }
  cp "$f" "$work/$name.exr"
  frames="$frames $work/$name.exr"
}

frames=""
capture es2gears 60 es2gears_x11
capture glxgears 60 glxgears
capture glmark2-shading 40 glmark2 -s 320x240 -b shading:shading=phong:duration=30
capture glmark2-texture 40 glmark2 -s 320x240 -b texture:duration=30
capture glmark2-refract 40 glmark2 -s 320x240 -b refract:duration=30
# Bright frames, where the key darkens and the lift cap does not bind.
capture glmark2-jellyfish 40 glmark2 -s 320x240 -b jellyfish:duration=30
capture glmark2-ideas 40 glmark2 -s 320x240 -b ideas:duration=30
set --
[ -n "$pictures" ] && set -- --images "$pictures"
# shellcheck disable=SC2086  # the frames' paths are ours, without spaces
"$hdrtm" look --frames $frames --hdr "$repo"/tests/data/hdr/*.exr "$@"
