#!/usr/bin/env bash
# Builds the match stream decoder's libFuzzer target with clang++-14 in its own build folder
# (the wire fuzzer's run_fuzz.sh configures another, so the two can run in parallel) and runs
# a fixed number of inputs over the committed seed corpus tools/fuzz/stream_corpus.
# Usage: run_stream_fuzz.sh SOURCE_DIR BUILD_DIR RUNS
set -euo pipefail
src=$1 build=$2 runs=$3
if ! command -v clang++-14 >/dev/null; then
  echo "run_stream_fuzz: clang++-14 is not installed (bash tools/setup.sh installs it)" >&2
  exit 1
fi
cmake -S "$src" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKUMITE_FUZZ=ON \
  -DKUMITE_BUILD_CLIENT=OFF >/dev/null
cmake --build "$build" --target kumite-stream-fuzz -j2 >/dev/null
work=$build/tools/fuzz/stream-corpus-work
mkdir -p "$work"
"$build/bin/kumite-stream-fuzz" -runs="$runs" -max_total_time=300 "$work" "$src/tools/fuzz/stream_corpus" 2>&1 | tail -n 3
