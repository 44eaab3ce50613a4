#!/usr/bin/env bash
# Builds the libFuzzer targets with clang++-14 (only the fuzzers need clang) and runs a fixed
# number of inputs of each over its committed seed corpus; prints one line per target with
# the inputs run and the corpus reached, and fails on the first target that crashes.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR RUNS [TARGET...]
#   TARGET: wire stream state record kv (default: all), each with its seed corpus
#   tools/fuzz/<target>_corpus (the wire's: tools/fuzz/corpus). A long campaign:
#   nice -n 19 bash tools/fuzz/run_fuzz.sh . build-fuzz 10000000   (no time limit per target then)
set -euo pipefail
src=$1 build=$2 runs=$3
shift 3
targets=("$@")
((${#targets[@]})) || targets=(wire stream state record kv)
if ! command -v clang++-14 >/dev/null; then
  echo "run_fuzz: clang++-14 is not installed (bash tools/setup.sh installs it)" >&2
  exit 1
fi
cmake -S "$src" -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKUMITE_FUZZ=ON \
  -DKUMITE_BUILD_CLIENT=OFF >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "kumite-$t-fuzz"); done
cmake --build "$build" "${build_targets[@]}" -j2 >/dev/null
# A short run (CI) is capped in time too; a long campaign runs its inputs to the end.
time_cap=()
((runs > 1000000)) || time_cap=(-max_total_time=300)
for t in "${targets[@]}"; do
  if [[ $t == wire ]]; then
    work=$build/tools/fuzz/corpus-work seeds=$src/tools/fuzz/corpus
  else
    work=$build/tools/fuzz/$t-corpus-work seeds=$src/tools/fuzz/${t}_corpus
  fi
  mkdir -p "$work"
  log=$build/tools/fuzz/$t-fuzz.log
  start=$(date +%s)
  # Data files are parsed whole: inputs of a few kB find what larger ones do, much faster.
  max_len=()
  [[ $t == kv ]] && max_len=(-max_len=4096)
  if ! "$build/bin/kumite-$t-fuzz" -runs="$runs" "${time_cap[@]}" "${max_len[@]}" -print_final_stats=1 "$work" "$seeds" >"$log" 2>&1; then
    echo "run_fuzz: kumite-$t-fuzz FAILED (log: $log)"
    grep -E "ERROR|SUMMARY|Test unit written|==[0-9]+==" "$log" | head -n 20
    exit 1
  fi
  done_runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
  corpus=$(grep -Eo 'corp: [0-9]+/[0-9.]+[a-zA-Z]*' "$log" | tail -n1 || echo "corp: ?")
  echo "run_fuzz: kumite-$t-fuzz: $done_runs inputs, no failure, $corpus, $(($(date +%s) - start)) s"
done
