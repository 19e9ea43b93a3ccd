#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, or runs one for a fixed number of inputs from a
# fixed seed, starting from its committed corpus (seeds and past crashes), which it leaves
# untouched. A crash fails the test; add the input it writes to tests/fuzz/corpus/<target>/ so
# that it stays a regression test.
#   run.sh build <build dir>              (once, before the runs: they share the build)
#   run.sh <build dir> <target> <runs>
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [[ $1 == build ]]; then
  [[ -f "$2/build.ninja" ]] || cmake -S "$here" -B "$2" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
  exec cmake --build "$2" >/dev/null
fi
build=$1 target=$2 runs=$3
# The leaks third-party libraries are known for (urdfdom's) are not the target's: the same
# suppressions as the test presets, also when run by hand.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/../sanitizers/lsan.supp:print_suppressions=0}
work=$(mktemp -d) crashes=$(mktemp -d) log=$(mktemp)
trap 'rm -rf "$work" "$crashes" "$log"' EXIT
cp -r "$here/corpus/${target%_fuzz}/." "$work/"
if ! "$build/$target" -seed=1 -runs="$runs" -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$crashes/" "$work" 2>"$log"; then
  tail -40 "$log"
  mkdir -p "$build/crashes"
  cp "$crashes"/* "$build/crashes/" 2>/dev/null || true
  echo "$target: crash; inputs kept in $build/crashes (copy them into tests/fuzz/corpus/${target%_fuzz}/)" >&2
  exit 1
fi
grep -E "^Done" "$log" | tail -1
