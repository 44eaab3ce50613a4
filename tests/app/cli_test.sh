#!/usr/bin/env bash
# Smoke tests of the kumite command line: real processes, checked outputs and exit codes.
# Usage: cli_test.sh KUMITE_BINARY DATA_DIR
set -u
kumite=$1
data=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_exit CODE PATTERN -- ARGS...: runs kumite ARGS, checks the exit code and that the
# combined output matches PATTERN (extended regex).
expect() {
  local code=$1 pattern=$2
  shift 3
  local out rc
  out=$("$kumite" "$@" 2>&1)
  rc=$?
  [[ $rc -eq $code ]] || fail "kumite $* exited $rc, wanted $code; output: $out"
  [[ $out =~ $pattern ]] || fail "kumite $* output did not match /$pattern/: $out"
}

line='^frame=[0-9]+ hash=[0-9a-f]{16} score=[0-9]+:[0-9]+$'
a=$("$kumite" --headless --frames 90 --seed 5 --quiet)
b=$("$kumite" --headless --frames 90 --seed 5 --quiet)
[[ $a =~ $line ]] || fail "final line has the wrong form: $a"
[[ $a == "$b" ]] || fail "same arguments gave different lines: '$a' vs '$b'"
[[ $a == frame=90\ * ]] || fail "wrong frame count: $a"
c=$("$kumite" --headless --frames 90 --seed 6 --quiet)
[[ $a != "$c" ]] || fail "another seed gave the same line: $a"

expect 0 "--frames" -- --headless --help
expect 2 "unrecognised option '--frobnicate'" -- --headless --frobnicate
expect 2 "--frames must be between" -- --headless --frames 0
expect 2 "invalid" -- --headless --frames many
expect 2 "--scenario must be" -- --headless --scenario dance
expect 2 "--distance must be" -- --headless --distance 9
expect 3 "no such directory" -- --headless --data "$scratch/none"

# Unknown commands and stray words are refused, naming them (and the likely command), exit 2.
expect 2 "unknown command 'hots'; did you mean 'kumite host'\?" -- hots
expect 2 "unknown command 'jion'; did you mean 'kumite join'\?" -- jion --headless --ai 1
expect 2 "unknown command 'dance' \(commands: host join" -- dance
expect 2 "unexpected argument 'x.kmr'" -- --headless x.kmr
expect 2 "unexpected arguments 'extra', 'words'" -- --headless --frames 5 extra words
expect 2 "unexpected argument 'stray'" -- host --headless --ai 1 stray
expect 2 "unexpected argument 'b'" -- join a b --headless --ai 1
expect 2 "needs the host's address" -- join --headless --ai 1
# an option's value is not a stray word
expect 0 "^frame=5 " -- --headless --frames 5 --quiet
# --version, anywhere before "--", with the project version (and the commit in a checkout)
expect 0 "^kumite [0-9]+\.[0-9]+\.[0-9]+( \(git [0-9a-f]{12}(-dirty)?\))?$" -- --version
expect 0 "^kumite [0-9]+\.[0-9]+\.[0-9]+" -- host --version
# the overview names every command
expect 0 "kumite host .*kumite join HOST" -- --help

# --data DIR is used: a copy with another substep count gives another hash.
cp -r "$data" "$scratch/data"
sed -i 's/^substeps = [0-9]*/substeps = 7/' "$scratch/data/params.kv"
d=$("$kumite" --headless --frames 90 --seed 5 --quiet --data "$scratch/data")
[[ $d =~ $line && $d != "$a" ]] || fail "--data was not used: '$d' vs '$a'"
sed -i 's/^substeps = 7/substeps = -1/' "$scratch/data/params.kv"
expect 3 "params.kv:[0-9]+: physics.substeps: must be in" -- --headless --data "$scratch/data"

# --json writes JSON (parsed with jq) that agrees with the final line; its doubles read back
# exactly (a distance of 17 significant digits comes back to the last bit).
out=$("$kumite" --headless --frames 60 --seed 5 --distance 0.70000000000000007 --quiet --json "$scratch/out.json") || fail "--json run failed"
[[ $(jq -r '"frame=\(.frame) hash=\(.hash) score=\(.score[0]):\(.score[1])"' "$scratch/out.json") == "$out" ]] ||
  fail "the JSON disagrees with the final line '$out': $(cat "$scratch/out.json")"
jq -e '.seed == 5 and .distance == 0.70000000000000007 and .distance != 0.7 and .result == "running" and .scenario == "random"' "$scratch/out.json" >/dev/null ||
  fail "the JSON does not hold the run's settings exactly: $(cat "$scratch/out.json")"
jq -e '.model_hash | test("^[0-9a-f]{16}$")' "$scratch/out.json" >/dev/null || fail "the JSON has no model hash"
# The hits of a longer scripted match: each one whole, and as many points as the score.
"$kumite" --headless --scenario sparring --frames 600 --quiet --json "$scratch/hits.json" >/dev/null || fail "--json sparring run failed"
jq -e '(.hits | length) > 0 and (.hits | map((.hand | IN("left", "right")) and (.target | IN("head", "chest")) and .speed > 0) | all)' "$scratch/hits.json" >/dev/null ||
  fail "the JSON's hits are missing or malformed: $(head -c 2000 "$scratch/hits.json")"
jq -e '([.hits[] | select(.fighter == 0) | .points] | add // 0) == .score[0] and ([.hits[] | select(.fighter == 1) | .points] | add // 0) == .score[1]' "$scratch/hits.json" >/dev/null ||
  fail "the JSON's hits do not add up to the score: $(head -c 2000 "$scratch/hits.json")"
expect 1 "cannot write" -- --headless --frames 5 --quiet --json "$scratch/no/such/dir/x.json"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
