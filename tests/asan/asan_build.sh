#!/usr/bin/env bash
# Configures the asan preset (ASan + UBSan, CMakePresets.json) in BUILD_DIR and builds the given
# targets there, niced: the asan: tests (tests/asan/CMakeLists.txt) run this while the other
# tests run, and the real-time network tests among them keep the CPU they need.
# Usage: asan_build.sh SOURCE_DIR BUILD_DIR LAUNCHER TARGET...   (LAUNCHER: "" or e.g. ccache)
set -euo pipefail
src=$1 build=$2 launcher=$3
shift 3
cd "$src"
cmake --preset asan -B "$build" -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
# The CPU time it took, for the README's account of CI's time.
TIMEFORMAT="asan_build: %U s user, %S s sys, %R s wall"
time nice -n 10 cmake --build "$build" "${targets[@]}" -j"$(nproc)"
