#!/bin/sh
# What a texture pack does to a real program (docs/shim.md, "Texture packs"): glmark2's texture
# scene under the shim on a private Xvfb, first dumping its textures, then with a pack that
# puts a real HDR photograph (tests/data/hdr/city.exr, its lights and sky at their own radiance) in place of
# the crate texture it dumped. Writes the tone-mapped frame of each run.
#   tools/look/texture_pack.sh BUILD_DIR PICTURES_DIR
# PICTURES_DIR (docs/images/look for the docs) gets texture-pack-without.png (the game's own
# crate) and texture-pack-with.png (the pack's radiance, tone-mapped).
set -eu
build=$(cd "$1" && pwd)
pictures=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
launcher="$build/bin/hdrshim"
[ -x "$launcher" ] || { echo "texture_pack.sh: build the launcher (bin/hdrshim) in $build" >&2; exit 1; }
command -v glmark2 >/dev/null || { echo "texture_pack.sh: glmark2 missing (scripts/setup)" >&2; exit 1; }
work=$(mktemp -d)
trap 'sh "$repo/tests/interpose/xvfb.sh" stop "$work/x"; rm -rf "$work"' EXIT
sh "$repo/tests/interpose/xvfb.sh" start "$work/x"
display=":$(cat "$work/x.display")"
frame=90

# glmark2's texture scene under the launcher with `$@` until frame $frame is captured.
run() {
  name=$1
  shift
  dir="$work/$name"
  env DISPLAY="$display" HDRSHIM_DT=0.016 "$launcher" --capture-dir "$dir" \
    --capture-frames "$frame" "$@" -- glmark2 -s 480x270 -b texture:duration=30 \
    >"$work/$name.log" 2>&1 &
  pid=$!
  out=$(printf '%s/*-frame%06d-output.png' "$dir" "$frame")
  for _ in $(seq 900); do
    # shellcheck disable=SC2086  # $out is a pattern
    ls $out >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  # shellcheck disable=SC2086
  f=$(ls $out 2>/dev/null | head -n 1)
  [ -n "$f" ] || { echo "texture_pack.sh: $name drew no frame $frame; its log:" >&2; cat "$work/$name.log" >&2; exit 1; }
  mkdir -p "$pictures"
  cp "$f" "$pictures/texture-pack-$name.png"
}

run without --texture-dump "$work/dump"
dumped=$(ls "$work/dump"/*.png 2>/dev/null)
[ "$(echo "$dumped" | wc -l)" -eq 1 ] && [ -n "$dumped" ] ||
  { echo "texture_pack.sh: expected glmark2's one texture in the dump, found: $dumped" >&2; exit 1; }
mkdir -p "$work/pack"
cp "$repo/tests/data/hdr/city.exr" "$work/pack/$(basename "$dumped" .png).exr"
run with --texture-pack "$work/pack"
echo "texture_pack.sh: $(basename "$dumped") replaced; pictures in $pictures"
