#!/usr/bin/env bash
# Match records through the real program: records written by `kumite --headless`, by a
# networked pair of headless peers over 127.0.0.1, re-simulated by `kumite replay FILE
# --headless` to the players' final line; broken, foreign and future records refused.
# Usage: replay_cli_test.sh CASE KUMITE DATA_DIR   (CASE: network local refused)
set -u
case_name=$1 kumite=$2 data=$3
scratch=$(mktemp -d)
host_pid=""
trap '[[ -n $host_pid ]] && kill -9 "$host_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
line='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'
export XDG_DATA_HOME=$scratch/xdg  # nothing lands in the real home

# replays NAME FINAL_LINE: `kumite replay NAME.kmr --headless` must agree and end with FINAL_LINE.
replays() {
  local out rc
  out=$(timeout 120 "$kumite" replay "$scratch/$1.kmr" --headless --quiet --data "$data" --json "$scratch/$1.json" 2>&1); rc=$?
  echo "$out"
  [[ $rc -eq 0 ]] || fail "$1: replay --headless exited $rc"
  [[ $(tail -n1 <<<"$out") == "$2" ]] || fail "$1: the re-simulation ends '$(tail -n1 <<<"$out")', the match ended '$2'"
  [[ $out == *"every recorded hash and snapshot agrees"* ]] || fail "$1: not every hash agreed"
  # The JSON report: ok, the same final state, every hash checked and nothing that disagreed.
  [[ $(jq -r '"frame=\(.frame) hash=\(.hash) score=\(.score[0]):\(.score[1])"' "$scratch/$1.json") == "$2" ]] ||
    fail "$1: the JSON report disagrees with the final line: $(cat "$scratch/$1.json")"
  jq -e '.ok and .hashes_checked > 0 and .disagreement_count == 0 and .disagreements == [] and .error == ""' "$scratch/$1.json" >/dev/null ||
    fail "$1: the JSON report does not say ok: $(cat "$scratch/$1.json")"
}

case $case_name in
network)
  # A networked match (headless bots: AI level 1, one generation, one thread): both peers'
  # records re-simulate to the final line both players printed.
  bots=(--headless --ai 1 --generations 1 --threads 1 --data "$data" --frames 150)
  timeout 150 "$kumite" host "${bots[@]}" --port 0 --bind 127.0.0.1 --record "$scratch/host.kmr" >"$scratch/host.out" 2>"$scratch/host.err" &
  host_pid=$!
  port=""
  for _ in $(seq 200); do
    port=$(grep -Eo 'UDP port [0-9]+' "$scratch/host.err" | grep -Eo '[0-9]+$' | head -n1)
    [[ -n $port ]] && break
    sleep 0.1
  done
  [[ -n $port ]] || { fail "the host never said its port: $(cat "$scratch/host.err")"; exit 1; }
  timeout 150 "$kumite" join "127.0.0.1:$port" "${bots[@]}" --record "$scratch/join.kmr" >"$scratch/join.out" 2>"$scratch/join.err"
  [[ $? -eq 0 ]] || fail "the joiner failed: $(cat "$scratch/join.err")"
  wait "$host_pid" || fail "the host failed: $(cat "$scratch/host.err")"
  host_pid=""
  final=$(tail -n1 "$scratch/host.out")
  [[ $final =~ $line ]] || fail "the host's final line: '$final'"
  [[ $(tail -n1 "$scratch/join.out") == "$final" ]] || fail "the peers disagree: '$final' vs '$(tail -n1 "$scratch/join.out")'"
  [[ $(od -An -tu1 -j4 -N1 "$scratch/host.kmr" | tr -d ' ') == 2 ]] || fail "the host's record is not version 2"
  replays host "$final"
  replays join "$final"
  ;;

local)
  # A local AI-against-AI match and a scripted one: their records re-simulate to the run's line.
  timeout 300 "$kumite" --headless --ai 1 --frames 60 --threads 1 --quiet --data "$data" --record "$scratch/ai.kmr" >"$scratch/ai.out" 2>"$scratch/ai.err" ||
    fail "the AI match failed: $(cat "$scratch/ai.err")"
  grep -q "match record saved to $scratch/ai.kmr" "$scratch/ai.err" || fail "the AI match did not say where its record is"
  replays ai "$(tail -n1 "$scratch/ai.out")"
  timeout 120 "$kumite" --headless --scenario sparring --frames 900 --quiet --data "$data" --record "$scratch/spar.kmr" >"$scratch/spar.out" 2>&1 ||
    fail "the scripted match failed"
  replays spar "$(tail -n1 "$scratch/spar.out")"
  [[ -z $(ls -A "$scratch" | grep tmp-) ]] || fail "a temporary file was left behind"
  ;;

refused)
  timeout 120 "$kumite" --headless --frames 200 --quiet --data "$data" --record "$scratch/r.kmr" >/dev/null 2>&1 || fail "no record"
  # expect NAME CODE PATTERN ARGS...: kumite ARGS exits CODE and says PATTERN.
  expect() {
    local name=$1 code=$2 pattern=$3 out rc
    shift 3
    out=$(timeout 60 "$kumite" "$@" 2>&1); rc=$?
    if [[ $rc -eq $code && $out == *"$pattern"* ]]; then echo "ok: $name: $(grep -m1 -F -- "$pattern" <<<"$out")"; else fail "$name: exit $rc (wanted $code), said: $out"; fi
  }
  size=$(stat -c %s "$scratch/r.kmr")
  head -c $((size / 2)) "$scratch/r.kmr" >"$scratch/half.kmr"
  expect truncated 1 "half.kmr: truncated" replay "$scratch/half.kmr" --headless --data "$data"
  expect "truncated in a window" 1 "half.kmr: truncated" replay "$scratch/half.kmr" --data "$data"
  head -c 3000 /dev/urandom >"$scratch/noise.kmr"
  expect foreign 1 "not a Kumite match record" replay "$scratch/noise.kmr" --headless --data "$data"
  cp "$scratch/r.kmr" "$scratch/future.kmr"
  printf '\x09' | dd of="$scratch/future.kmr" bs=1 seek=4 conv=notrunc status=none
  expect future 1 "record version 9 is newer than this build reads (1 to 2)" replay "$scratch/future.kmr" --headless --data "$data"
  : >"$scratch/empty.kmr"
  expect empty 1 "empty file" replay "$scratch/empty.kmr" --headless --data "$data"
  expect missing 1 "cannot read $scratch/none.kmr" replay "$scratch/none.kmr" --headless --data "$data"
  expect "no file" 2 "kumite replay needs a record" replay --headless
  expect "bad speed" 2 "--speed must be between 0.12 and 4" replay "$scratch/r.kmr" --speed 9
  expect "window option headless" 2 "--size is a window option" replay "$scratch/r.kmr" --headless --size 800x600
  # Another model: the data folder changed under the record.
  cp -r "$data" "$scratch/data2"
  sed -i 's/^points_to_win = 100/points_to_win = 99/' "$scratch/data2/params.kv"
  expect "another model" 1 "played with another model" replay "$scratch/r.kmr" --headless --data "$scratch/data2"
  ;;
*) fail "unknown case $case_name" ;;
esac
[[ $failures -eq 0 ]] && echo "all passed" || echo "$failures failures"
[[ $failures -eq 0 ]]
