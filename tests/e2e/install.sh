#!/usr/bin/env bash
# End-to-end: `cmake --install` of the build tree into a fresh prefix, then a program outside the
# tree (tests/install) found through find_package(crushband), built and run: its lines must be the
# damage law's value at κ = 2κ0, the same value back from a CSV, and the project version.
set -euo pipefail
cmake=$1 build=$2 consumer=$3 cxx=$4 version=$5 work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { "$@" > "$work/log" 2>&1 || { echo "failed: $*"; cat "$work/log"; exit 1; }; }
run "$cmake" --install "$build" --prefix "$work/prefix"
[ -x "$work/prefix/bin/crushband" ] || { echo "crushband not installed"; exit 1; }
run "$cmake" -S "$consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$work/prefix"
run "$cmake" --build "$work/build"
printf 'damage 0.658030\ncsv 0.658030\nversion %s\n' "$version" > "$work/expected"
(cd "$work" && ./build/consumer) > "$work/printed"
diff "$work/expected" "$work/printed" || { echo "the installed libraries printed other values"; exit 1; }
