#!/usr/bin/env bash
# Smoke test of the kumite-bench command line: usage errors exit 2 with a message naming the
# flag, and short real runs of every benchmark print their tables and write JSON (parsed
# with jq) whose costs are positive.
# usage: cli_test.sh PATH/TO/kumite-bench PATH/TO/kumite (kumite records a match for the seek benchmark)
set -u
BENCH=$1
KUMITE=$2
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
# has FILE FILTER: the jq FILTER is true of the JSON FILE.
has() { jq -e "$2" "$1" >/dev/null || fail "$(basename "$1") is not what '$2' wants: $(cat "$1")"; }
has "$DIR/physics.json" '.us_per_frame > 0 and .us_per_substep > 0 and .substeps > 0 and .frames > 0'
"$BENCH" substeps --counts 2,4 --reference 8 --frames 30 --json "$DIR/substeps.json" >"$DIR/substeps.txt" 2>/dev/null || fail "substeps run failed"
has "$DIR/substeps.json" '.reference == 8 and (.rows | map(.substeps)) == [2, 4] and (.rows | map(.us_per_frame > 0 and .hand_error_p50_cm >= 0) | all)'

"$BENCH" planner --frames 5 --repeat 2 --json "$DIR/planner.json" >"$DIR/planner.txt" || fail "planner run failed"
grep -q "fastest of 2 runs" "$DIR/planner.txt" || fail "planner did not say how many runs it kept the fastest of"
grep -q "slowest run" "$DIR/planner.txt" || fail "planner did not print the slowest run"
# 2 thread counts of one planner + the local match's 3 schedules, each with its slowest run
has "$DIR/planner.json" '.repeat == 2 and (.runs | map(.threads)) == [1, 2] and (.local_match | length) == 3'
has "$DIR/planner.json" '[.runs[], .local_match[]] | map(.slowest_run_ms_per_frame >= .ms_per_frame and .ms_per_frame > 0) | all'
has "$DIR/planner.json" '.speed_two_planners > 0 and .speed_two_planners <= 1'
"$BENCH" ai --versus spam --levels 1 --frames 30 --matches 1 --json "$DIR/ai.json" >"$DIR/ai.txt" || fail "ai --versus run failed"
grep -q "ai versus spam" "$DIR/ai.txt" || fail "ai --versus printed no table"
grep -q "chest-to-chest distance median" "$DIR/ai.txt" || fail "ai printed no chest-to-chest distance"
has "$DIR/ai.json" '.versus == "spam" and .frames == 30 and (.levels | map(.level)) == [1] and .clinch_share >= 0 and (.seen | length) == 3'
"$BENCH" cmaes --function sphere --dim 3 --seeds 2 --json "$DIR/cmaes.json" >"$DIR/cmaes.txt" || fail "cmaes run failed"
has "$DIR/cmaes.json" '.function == "sphere" and .dim == 3 and .target == 1e-10 and (.runs | map(.seed)) == [0, 1] and .reached + .failed == 2'
has "$DIR/cmaes.json" '.runs | map(.reached == false or .best < 1e-10) | all'
"$KUMITE" --headless --frames 200 --quiet --record "$DIR/r.kmr" >/dev/null 2>&1 || fail "no record for the seek benchmark"
"$BENCH" seek --record "$DIR/r.kmr" --seeks 5 --json "$DIR/seek.json" >"$DIR/seek.txt" || fail "seek run failed"
has "$DIR/seek.json" '.frames > 0 and .seeks == 5 and .keyframes >= 1 and .ms.max >= .ms.mean and .ms.mean > 0 and (.target_met | type) == "boolean"'
"$BENCH" quality --trials 1 --only move --threads 1 --json "$DIR/quality.json" >"$DIR/quality.txt" 2>/dev/null || fail "quality run failed"
has "$DIR/quality.json" '.trials == 1 and .move.error_median_cm >= 0 and (.cmaes.covariance | IN("diagonal", "full")) and (has("punch_passive") | not)'
"$BENCH" tradeoff --trials 1 --frames 5 --repeat 1 --only fast --json "$DIR/tradeoff.json" >"$DIR/tradeoff.txt" 2>/dev/null || fail "tradeoff run failed"
# the reference (baseline by default) is measured too, first; its ratios are 1, and it plays the blocking trials against itself both ways alike
has "$DIR/tradeoff.json" '.reference == "baseline" and (.configurations | map(.rollouts)) == ["baseline", "fast"] and (.configurations | map(.two_planners_ms > 0 and .speed_two_planners > 0 and (.let_through_rate | type) == "number") | all) and .configurations[0].two_planners_ms_ratio == 1 and .configurations[0].blocking_hit_rate == .configurations[0].let_through_rate'
echo "kumite-bench command line: ok"
