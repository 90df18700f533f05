#!/bin/sh
# Installs the build into a temporary prefix (`cmake --install BUILD --prefix TMP`), checks the
# layout, runs the INSTALLED launcher on an OSMesa program (the installed shim must be the one
# loaded, and it must capture a frame), and builds the tm* example program against the
# installed libtonemap with `pkg-config --cflags --libs tonemap` (the tm* example, in C, and
# tonemap_consumer.cpp) and runs them.
#   install_test.sh CMAKE BUILD SOURCE LIBDIR SHIM_DIR PRELOAD_DIR SHIM32_DIR OSMESA_SCENE [OSMESA_SCENE32]
# LIBDIR: CMAKE_INSTALL_LIBDIR; SHIM_DIR, PRELOAD_DIR: HDRSHIM_LIB_DIR, HDRSHIM_PRELOAD_DIR
# (cmake/Multilib.cmake); SHIM32_DIR: where the 32-bit shim installs, "" when not built;
# OSMESA_SCENE32: the 32-bit osmesa_scene, run by the same launcher (through qemu-i386 where
# the kernel cannot run it).
set -eu
[ $# -eq 8 ] || [ $# -eq 9 ] || { echo "usage: install_test.sh CMAKE BUILD SOURCE LIBDIR SHIM_DIR PRELOAD_DIR SHIM32_DIR OSMESA_SCENE [OSMESA_SCENE32]" >&2; exit 2; }
cmake=$1 build=$2 source=$3 libdir=$4 shim_dir=$5 preload_dir=$6 shim32_dir=$7 osmesa_scene=$8
osmesa_scene32=${9-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log" >&2; fail "cmake --install failed"; }

# The layout.
for f in bin/hdrshim bin/hdrtm bin/hdrterrain \
  "$shim_dir/libhdrshim.so" "$shim_dir/libhdrshim_impl.so" \
  include/tonemap/tm.h include/tonemap/gpu.hpp include/tonemap/reference.hpp \
  "$libdir/libtonemap_reference.a" "$libdir/libtonemap_gpu.a" "$libdir/libtonemap_glad.a" \
  "$libdir/libtonemap_io.a" "$libdir/libtonemap_files.a" "$libdir/libtonemap_cpu.a" \
  "$libdir/pkgconfig/tonemap.pc" share/man/man1/hdrshim.1 share/man/man1/hdrtm.1 \
  share/doc/hdrshim/README.md share/doc/hdrshim/docs/shim.md \
  share/doc/hdrshim/docs/hdrshim.conf share/bash-completion/completions/hdrshim; do
  [ -f "$prefix/$f" ] || fail "$f is not installed ($prefix: $(cd "$prefix" && find . -type f | head -50 | tr '\n' ' '))"
done
for p in hdrshim hdrtm hdrterrain; do [ -x "$prefix/bin/$p" ] || fail "bin/$p is not executable"; done
if [ -n "$shim32_dir" ]; then
  for f in libhdrshim.so libhdrshim_impl.so; do
    readelf -h "$prefix/$shim32_dir/$f" | grep -q 'Class: *ELF32' ||
      fail "$shim32_dir/$f is not the 32-bit shim"
  done
fi
# The installed shim exports what the built one does (the interposed names alone).
nm -D --defined-only "$build/$shim_dir/libhdrshim.so" | awk '{print $NF}' | sort >"$work/built.sym"
nm -D --defined-only "$prefix/$shim_dir/libhdrshim.so" | awk '{print $NF}' | sort >"$work/installed.sym"
cmp -s "$work/built.sym" "$work/installed.sym" || fail "the installed libhdrshim.so exports other names"

# The man page: every option of `hdrshim --help`, every variable of docs/shim.md's table, and
# no path of the build.
man=$prefix/share/man/man1/hdrshim.1
options=$("$prefix/bin/hdrshim" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u)
[ -n "$options" ] || fail "hdrshim --help lists no option"
for option in $options; do
  grep -q -F -- "$(printf %s "$option" | sed 's/-/\\-/g')" "$man" || fail "hdrshim.1 lacks $option"
done
variables=$(grep -o '^| `HDRSHIM[A-Z_]*`' "$source/docs/shim.md" | tr -d '|` ' | sort -u)
[ -n "$variables" ] || fail "docs/shim.md's table of variables was not found"
for variable in $variables HDRSHIM_LIBRARY; do
  grep -q -x -F ".B $variable" "$man" || fail "hdrshim.1's ENVIRONMENT lacks $variable"
done
! grep -q "$build" "$man" || fail "hdrshim.1 names the build folder $build"

# The bash completion: the launcher's options, then the program's name (from PATH).
completion=$prefix/share/bash-completion/completions/hdrshim
complete_words() {  # the completions of the last of the words given
  PATH="$prefix/bin:$PATH" bash -c '. "$1"; shift; COMP_WORDS=("$@");
    COMP_CWORD=$(($# - 1)); _hdrshim; printf "%s\n" "${COMPREPLY[@]}"' sh "$completion" "$@"
}
[ "$(complete_words hdrshim --zone | tr '\n' ' ')" = "--zones --zone-tolerance " ] ||
  fail "the completion of 'hdrshim --zone' is '$(complete_words hdrshim --zone)'"
complete_words hdrshim --zones 8 hdrt | grep -qx hdrtm ||
  fail "the completion of 'hdrshim --zones 8 hdrt' lacks hdrtm: $(complete_words hdrshim --zones 8 hdrt)"

# The installed launcher preloads PREFIX/$LIB/libhdrshim.so, and that is the library loaded.
clean="env -u HDRSHIM_LIBRARY -u LD_PRELOAD XDG_CONFIG_HOME=$work/config"
preload=$($clean "$prefix/bin/hdrshim" -- sh -c 'printf %s "$LD_PRELOAD"')
[ "$preload" = "$prefix/$preload_dir/libhdrshim.so" ] ||
  fail "the installed launcher preloads '$preload', not '$prefix/$preload_dir/libhdrshim.so'"
$clean "$prefix/bin/hdrshim" -- cat /proc/self/maps >"$work/maps"
grep -q " $prefix/$shim_dir/libhdrshim.so\$" "$work/maps" ||
  fail "the installed launcher did not load $prefix/$shim_dir/libhdrshim.so: $(grep hdrshim "$work/maps")"

# The shim is active in an OSMesa program started by the installed launcher: it captures.
$clean HDRSHIM_LOG=info "$prefix/bin/hdrshim" --capture-dir "$work/captures" --capture-frames 0 -- \
  "$osmesa_scene" "$work/scene.ppm" 2 >"$work/scene.log" 2>&1 ||
  { cat "$work/scene.log" >&2; fail "osmesa_scene under the installed launcher failed"; }
ls "$work/captures"/ctx*-frame000000-input.exr >/dev/null 2>&1 ||
  { cat "$work/scene.log" >&2; fail "the installed shim captured nothing in $work/captures"; }

# The same launcher and LD_PRELOAD give a 32-bit program the installed 32-bit shim ($LIB).
if [ -n "$osmesa_scene32" ]; then
  run32=""  # osmesa_scene without arguments exits 2; 126: the kernel cannot execute it
  "$osmesa_scene32" >/dev/null 2>&1 || [ $? -ne 126 ] || run32=qemu-i386
  $clean "$prefix/bin/hdrshim" --capture-dir "$work/captures32" --capture-frames 0 -- \
    $run32 "$osmesa_scene32" "$work/scene32.ppm" 2 >"$work/scene32.log" 2>&1 ||
    { cat "$work/scene32.log" >&2; fail "the 32-bit osmesa_scene under the installed launcher failed"; }
  ls "$work/captures32"/ctx*-frame000000-input.exr >/dev/null 2>&1 ||
    { cat "$work/scene32.log" >&2; fail "the installed 32-bit shim captured nothing"; }
fi

# Programs built against the installed tree alone, with pkg-config (copied away from the
# sources, so that no header of the source tree is found beside them).
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
cp "$source/tools/tm_example/tm_example.c" "$source/tests/install/tonemap_consumer.cpp" "$work/"
flags=$(pkg-config --cflags --libs tonemap egl glesv2 stb) || fail "pkg-config cannot read tonemap.pc"
case "$flags" in *"$build"*) fail "tonemap.pc names the build folder: $flags" ;; esac
cc -o "$work/tm_example" "$work/tm_example.c" $flags 2>"$work/cc.log" ||
  { cat "$work/cc.log" >&2; fail "cc tm_example.c \$(pkg-config --cflags --libs tonemap ...) failed: $flags"; }
"$work/tm_example" "$work/result.png" >"$work/tm_example.out" 2>&1 ||
  { cat "$work/tm_example.out" >&2; fail "tm_example built against the installed tree failed"; }
[ "$(grep -c '^frame .*: log-average' "$work/tm_example.out")" -gt 0 ] && [ -s "$work/result.png" ] ||
  fail "tm_example printed no statistics or wrote no result: $(cat "$work/tm_example.out")"
# The C++ API: the log-average of an image, as the installed hdrtm computes it.
c++ -std=c++20 -o "$work/tonemap_consumer" "$work/tonemap_consumer.cpp" \
  $(pkg-config --cflags --libs tonemap) 2>"$work/cxx.log" ||
  { cat "$work/cxx.log" >&2; fail "c++ tonemap_consumer.cpp \$(pkg-config --cflags --libs tonemap) failed"; }
image=$source/tests/data/hdr/city.exr
ours=$("$work/tonemap_consumer" "$image") || fail "tonemap_consumer failed"
"$prefix/bin/hdrtm" stats "$image" --json "$work/stats.json" >/dev/null || fail "the installed hdrtm failed"
theirs=$(sed -n 's/.*"log_average": *\([^,]*\),*/\1/p' "$work/stats.json")
# The same code on the same image: equal but for the last digits of the printing (1e-12).
awk -v a="$ours" -v b="$theirs" 'BEGIN { d = a - b; exit !(b > 0 && d * d <= 1e-24 * b * b) }' ||
  fail "tonemap_consumer's log-average $ours is not the installed hdrtm's $theirs"
echo "install_test: installed into $prefix and ran from there"
