#!/usr/bin/env bash
# Installs this build into a scratch prefix, builds tests/out_of_tree/minimal_backend against it as a
# separate CMake project, and checks that the installed `haptel plugins` loads it.
set -euo pipefail
build_dir="$1"; source_dir="$2"; work="$3"; sanitize="${4:-}"
rm -rf "$work"
# A sanitized runtime library can only be loaded into a program built with the same sanitizers (the
# ASan runtime must come first), so the consumer projects get the build's sanitizer flags too.
consumer_flags=()
if [ -n "$sanitize" ]; then
  f="-fsanitize=$sanitize"
  consumer_flags=("-DCMAKE_C_FLAGS=$f" "-DCMAKE_CXX_FLAGS=$f" "-DCMAKE_EXE_LINKER_FLAGS=$f")
fi
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
cmake -S "$source_dir/tests/out_of_tree/minimal_backend" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release "${consumer_flags[@]}" >/dev/null
cmake --build "$work/build" >/dev/null
so="$(find "$work/build" -name 'libminimal_backend.so' | head -1)"
[ -n "$so" ] || { echo "FAIL: the plug-in was not built"; exit 1; }
listing="$(HAPTEL_PLUGIN_PATH="$(dirname "$so")" "$work/prefix/bin/haptel" plugins)"
echo "$listing"
echo "$listing" | grep -Eq '^  minimal_backend +backend +1\.1 +0\.1\.0' || { echo "FAIL: minimal_backend not listed"; exit 1; }
# the installed runtime finds its own installed plug-ins without any environment
"$work/prefix/bin/haptel" plugins | grep -Eq '^  fake +backend' || { echo "FAIL: installed fake backend not found"; exit 1; }
cmake --install "$work/build" --prefix "$work/prefix" >/dev/null
"$work/prefix/bin/haptel" plugins | grep -Eq '^  minimal_backend +backend' || { echo "FAIL: installed minimal_backend not found"; exit 1; }
echo "out-of-tree plug-in: OK"

# the runtime library, embedded in a C program built against the install
cmake -S "$source_dir/tests/out_of_tree/embed_runtime" -B "$work/embed" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release "${consumer_flags[@]}" >/dev/null
cmake --build "$work/embed" >/dev/null
printf 'backend: {plugin: fake}\ninput: {plugin: recorded_poses, file: recordings/reach_clutch.csv}\nwarp: 1\n' > "$work/bad.yaml"
"$work/embed/embed_runtime" "$work/prefix/share/haptel/assets/configs/fake.yaml" "$work/bad.yaml" "$work/embed_out"
[ -s "$work/embed_out/summary.json" ] || { echo "FAIL: embedded run wrote no summary"; exit 1; }
echo "embedded runtime library: OK"
rm -rf "$work"
