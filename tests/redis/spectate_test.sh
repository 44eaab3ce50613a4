#!/usr/bin/env bash
# `kumite --headless --publish redis://...` and `kumite spectate redis://... --headless` as real
# processes against real redis-server processes on free 127.0.0.1 ports (tests/redis_fixture.sh
# starts and always stops them). Every process runs under `timeout`.
# Usage: spectate_test.sh CASE KUMITE DATA_DIR
#   replica: a match published to a primary is watched on its replica from the start and, by a
#            spectator joining mid-match, from the latest snapshot: all end with the match's line.
#   kill:    the primary is killed mid-match and restarted: the match and its final line are
#            those of the same match without --publish, the outage is logged once, and a
#            spectator of the restarted stream still ends with the match's line.
#   usage:   bad addresses and a stream that is not there are refused with a reason.
set -u
case_name=$1 kumite=$2 data=$3
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../redis_fixture.sh
source "$here/redis_fixture.sh"
scratch=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done  # only those still running are ours to end
  wait 2>/dev/null
  rm -rf "$scratch"
}
trap cleanup EXIT
redis_fixture_trap
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
line='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'
match=(--headless --ai 1 --threads 1 --seed 7 --data "$data")
last_line() { tail -n 1 "$scratch/$1.out"; }

# spawn NAME SECONDS CMD...: CMD in the background (stdout/stderr in NAME.out/.err), killed
# after SECONDS; sets spawned.
spawn() {
  local name=$1 seconds=$2
  shift 2
  timeout -s KILL "$seconds" "$@" >"$scratch/$name.out" 2>"$scratch/$name.err" &
  spawned=$!
  pids+=("$spawned")
}

# snapshots PORT MATCH: how many snapshot entries the stream holds.
snapshots() { timeout 5 redis-cli -p "$1" XRANGE "kumite:$2" - + 2>/dev/null | grep -c '^snapshot$'; }

# wait_until SECONDS CMD...: polls CMD until it succeeds; false after SECONDS.
wait_until() {
  local seconds=$1 i
  shift
  for ((i = 0; i < seconds * 10; i++)); do "$@" && return 0; sleep 0.1; done
  return 1
}

case $case_name in
replica)
  redis_start primary
  redis_start replica "$primary"
  # A spectator waiting on the replica before the match starts watches it from frame 0.
  spawn early 200 "$kumite" spectate "redis://127.0.0.1:$replica/r1" --headless --from-start --data "$data"
  early=$spawned
  spawn match 200 "$kumite" "${match[@]}" --frames 240 --publish "redis://127.0.0.1:$primary/r1"
  match_pid=$spawned
  # Once the snapshot of frame 150 is on the replica, a spectator joins from it, mid-match.
  wait_until 150 bash -c "(( \$(timeout 5 redis-cli -p $replica XRANGE kumite:r1 - + | grep -c '^snapshot\$') >= 2 ))" ||
    fail "the snapshot of frame 150 never reached the replica"
  kill -0 "$match_pid" 2>/dev/null || fail "the match ended before the late spectator joined (nothing to join mid-match)"
  spawn late 200 "$kumite" spectate "redis://127.0.0.1:$replica/r1" --headless --data "$data" --json "$scratch/late.json"
  late=$spawned
  wait "$match_pid" || fail "the match exited $?: $(cat "$scratch/match.err")"
  wait "$early" || fail "the early spectator exited $?: $(cat "$scratch/early.err")"
  wait "$late" || fail "the late spectator exited $?: $(cat "$scratch/late.err")"
  [[ $(last_line match) =~ $line ]] || fail "the match printed no final line: $(cat "$scratch/match.out")"
  [[ $(last_line early) == "$(last_line match)" ]] || fail "from the start: '$(last_line early)', the match: '$(last_line match)'"
  [[ $(last_line late) == "$(last_line match)" ]] || fail "mid-match: '$(last_line late)', the match: '$(last_line match)'"
  grep -q '"first_frame": 150' "$scratch/late.json" || fail "the late spectator did not start at the snapshot of frame 150: $(cat "$scratch/late.json")"
  grep -q 'watched to the end, the players agreed' "$scratch/late.out" || fail "late summary: $(cat "$scratch/late.out")"
  cat "$scratch/early.out" "$scratch/late.out" "$scratch/late.err"
  ;;

kill)
  redis_start primary
  spawn reference 200 "$kumite" "${match[@]}" --frames 400 --quiet
  reference=$spawned
  spawn match 200 "$kumite" "${match[@]}" --frames 400 --publish "redis://127.0.0.1:$primary/k1"
  match_pid=$spawned
  wait_until 100 bash -c "timeout 5 redis-cli -p $primary XRANGE kumite:k1 - + | grep -q '^frames\$'" || fail "no frames reached Redis"
  redis_kill "$primary"
  # The match goes on without Redis; it says so once.
  wait_until 60 grep -q 'the match goes on' "$scratch/match.err" || fail "the outage was not logged: $(cat "$scratch/match.err")"
  redis_restart "$primary"
  wait "$match_pid" || fail "the match exited $?: $(cat "$scratch/match.err")"
  wait "$reference" || fail "the reference match exited $?"
  [[ $(last_line match) =~ $line ]] || fail "the match printed no final line: $(cat "$scratch/match.out")"
  [[ $(last_line match) == "$(last_line reference)" ]] || fail "with Redis killed: '$(last_line match)', without --publish: '$(last_line reference)'"
  n=$(grep -c 'the match goes on' "$scratch/match.err")
  [[ $n -eq 1 ]] || fail "the outage was logged $n times"
  grep -q 'again' "$scratch/match.err" || fail "the publisher never said it publishes again: $(cat "$scratch/match.err")"
  # The restarted Redis got the header again and the rest of the match (with its later snapshots):
  # a spectator of it ends with the match's line.
  timeout 60 "$kumite" spectate "redis://127.0.0.1:$primary/k1" --headless --data "$data" >"$scratch/after.out" 2>"$scratch/after.err" ||
    fail "the spectator after the restart exited $?: $(cat "$scratch/after.err")"
  [[ $(last_line after) == "$(last_line match)" ]] || fail "after the restart: '$(last_line after)', the match: '$(last_line match)'"
  cat "$scratch/match.err" "$scratch/after.out"
  ;;

usage)
  redis_start primary
  for bad in "redis://127.0.0.1" "redis://127.0.0.1:0/m" "redis://u:p@127.0.0.1/m"; do
    timeout 10 "$kumite" spectate "$bad" --headless --data "$data" >"$scratch/bad.out" 2>"$scratch/bad.err"
    rc=$?
    [[ $rc -eq 2 ]] || fail "'$bad': exit $rc, wanted 2"
    grep -q 'redis://HOST\[:PORT\]/MATCH' "$scratch/bad.err" || fail "'$bad': no reason: $(cat "$scratch/bad.err")"
    timeout 10 "$kumite" --headless --frames 5 --publish "$bad" --data "$data" >"$scratch/bad.out" 2>"$scratch/bad.err"
    rc=$?
    [[ $rc -eq 2 ]] || fail "--publish '$bad': exit $rc, wanted 2"
  done
  timeout 10 "$kumite" spectate "redis://127.0.0.1:$primary/none" --data "$data" >"$scratch/win.out" 2>"$scratch/win.err"
  [[ $? -eq 2 ]] && grep -q 'add --headless' "$scratch/win.err" || fail "a window on a Redis stream: $(cat "$scratch/win.err")"
  # Nothing there: the spectator gives up after --timeout-ms with the reason and exit 5.
  timeout 20 "$kumite" spectate "redis://127.0.0.1:$primary/none" --headless --timeout-ms 1500 --data "$data" \
    >"$scratch/none.out" 2>"$scratch/none.err"
  rc=$?
  [[ $rc -eq 5 ]] || fail "a missing stream: exit $rc, wanted 5: $(cat "$scratch/none.err")"
  grep -q 'nothing new on redis://127.0.0.1' "$scratch/none.err" || fail "a missing stream: no reason: $(cat "$scratch/none.err")"
  # Not a Kumite stream.
  timeout 5 redis-cli -p "$primary" XADD kumite:other '*' hello world >/dev/null
  timeout 20 "$kumite" spectate "redis://127.0.0.1:$primary/other" --headless --data "$data" >"$scratch/o.out" 2>"$scratch/o.err"
  rc=$?
  [[ $rc -eq 5 ]] && grep -q 'does not start with a Kumite match header' "$scratch/o.err" ||
    fail "a foreign stream: exit $rc: $(cat "$scratch/o.err")"
  # A publisher with no Redis at all: the match still ends with its line.
  port=$(redis_free_port)
  timeout 60 "$kumite" --headless --frames 30 --publish "redis://127.0.0.1:$port/x" --data "$data" >"$scratch/p.out" 2>"$scratch/p.err"
  rc=$?
  [[ $rc -eq 0 && $(last_line p) =~ $line ]] || fail "publishing to no Redis: exit $rc: $(cat "$scratch/p.out" "$scratch/p.err")"
  grep -q 'could not publish all entries' "$scratch/p.err" || fail "publishing to no Redis: not reported: $(cat "$scratch/p.err")"
  ;;
*)
  echo "unknown case $case_name" >&2
  exit 2
  ;;
esac

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "spectate $case_name: ok"
