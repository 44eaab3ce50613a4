#!/usr/bin/env bash
# Smoke test of the kumite-bench command line: usage errors exit 2 with a message naming the
# flag, and short real runs of physics and planner print their tables and write JSON whose
# costs are positive.
# usage: cli_test.sh PATH/TO/kumite-bench
set -u
BENCH=$1
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for args in "nosuch" "planner --repeat 0" "planner --repeat 101" "planner --frames 2" "physics --bogus" \
            "quality --trials x" "quality --distance 5" "ai --versus nosuch" "ai --versus spam --levels 4" "cmaes --function nosuch" \
            "tradeoff --trials x" "tradeoff --only nosuch" "planner --rollouts nosuch"; do
  "$BENCH" $args >/dev/null 2>"$DIR/err"
  rc=$?
  [ $rc -eq 2 ] || fail "'$args' exited $rc, expected 2"
  grep -q "kumite-bench" "$DIR/err" || fail "'$args' printed no message"
done
"$BENCH" planner --repeat 0 2>&1 | grep -q -- "--repeat must be between 1 and 100" || fail "--repeat 0 not explained"

"$BENCH" physics --frames 30 --repeat 2 --json "$DIR/physics.json" >"$DIR/physics.txt" || fail "physics run failed"
grep -q "us per 1/30 s frame" "$DIR/physics.txt" || fail "physics printed no frame cost"
grep -Eq '"us_per_frame": [0-9]*[1-9]' "$DIR/physics.json" || fail "physics JSON has no positive frame cost: $(cat "$DIR/physics.json")"

"$BENCH" planner --frames 5 --repeat 2 --json "$DIR/planner.json" >"$DIR/planner.txt" || fail "planner run failed"
grep -q "fastest of 2 runs" "$DIR/planner.txt" || fail "planner did not say how many runs it kept the fastest of"
grep -q "slowest run" "$DIR/planner.txt" || fail "planner did not print the slowest run"
grep -q '"repeat": 2' "$DIR/planner.json" || fail "planner JSON lacks repeat"
# 2 thread counts of one planner + the local match's 2 schedules
[ "$(grep -o '"slowest_run_ms_per_frame"' "$DIR/planner.json" | wc -l)" -eq 4 ] || fail "planner JSON lacks the slowest run per thread count and schedule"
grep -Eq '"speed_two_planners": [0-9.]*[1-9]' "$DIR/planner.json" || fail "planner JSON has no positive speed_two_planners"
"$BENCH" ai --versus spam --levels 1 --frames 30 --matches 1 --json "$DIR/ai.json" >"$DIR/ai.txt" || fail "ai --versus run failed"
grep -q "ai versus spam" "$DIR/ai.txt" || fail "ai --versus printed no table"
grep -q "chest-to-chest distance median" "$DIR/ai.txt" || fail "ai printed no chest-to-chest distance"
grep -q '"clinch_share"' "$DIR/ai.json" || fail "ai JSON lacks the clinch share"
echo "kumite-bench command line: ok"
