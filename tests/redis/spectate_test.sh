#!/usr/bin/env bash
# Publishing to Redis and watching from it, as real processes against real redis-server
# processes on free 127.0.0.1 ports (tests/redis_fixture.sh starts and always stops them) and
# real networked matches over 127.0.0.1 (tests/match_fixture.sh). Every process is bounded in time.
# Usage: spectate_test.sh CASE KUMITE DATA_DIR [PNG_PROBE]
#   replica: a match published to a primary is watched on its replica from the start and, by a
#            spectator joining mid-match, from the latest snapshot: all end with the match's line.
#   kill:    the primary is killed mid-match and restarted: the match and its final line are
#            those of the same match without --publish, the outage is logged once, and a
#            spectator of the restarted stream still ends with the match's line.
#   host:    kumite host --publish: a spectator on the replica ends with the players' line; an
#            ENet spectator re-publishes what it watches and records it; a Redis spectator
#            records too; kumite replay re-simulates both streams and both records to the
#            players' final line.
#   host-kill: Redis killed mid-match under a publishing host: the players' match ends as
#            agreed, the host logs the outage once and publishes again after the restart.
#   window:  kumite spectate redis://... in a window under Xvfb (exit 77 without Xvfb): the
#            match, the players' names and the stream's position; a screenshot.
#   usage:   bad addresses and a stream that is not there are refused with a reason.
set -u
case_name=$1 kumite=$2 data=$3 probe=${4:-}
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../redis_fixture.sh
source "$here/redis_fixture.sh"
# shellcheck source=../match_fixture.sh
source "$here/match_fixture.sh"  # spawn, wait_for, start_host, start_joiner, spectator, end_match, ...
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
match=(--headless --ai 1 --threads 1 --seed 7 --data "$data")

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
  [[ $(json "$scratch/late.json" .first_frame) == 150 ]] || fail "the late spectator did not start at the snapshot of frame 150: $(cat "$scratch/late.json")"
  [[ $(json "$scratch/late.json" '.source == "redis://127.0.0.1:'"$replica"'/r1" and .complete and .agreed') == true ]] ||
    fail "the late spectator's JSON does not name its stream or say it watched to the end: $(cat "$scratch/late.json")"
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

host)
  redis_start primary
  redis_start replica "$primary"
  start_host h 300 --spectator-delay 1 --publish "redis://127.0.0.1:$primary/h1"
  # On the replica from frame 0, recording what it watches.
  spawn rspec 200 "$kumite" spectate "redis://127.0.0.1:$replica/h1" --headless --from-start --record "$scratch/rspec.kmr" \
    --json "$scratch/rspec.json" --data "$data"
  rspec_pid=$spawned
  # An ENet spectator re-publishing what it watches (to h2) and recording it.
  spectator espec --publish "redis://127.0.0.1:$primary/h2" --record "$scratch/espec.kmr"
  espec_pid=$spectator_pid
  wait_for "$scratch/h-host.err" "spectator 'espec' is watching" >/dev/null || fail "the ENet spectator never watched"
  start_joiner h 300
  # Once the snapshot of frame 150 is on the replica, a spectator joins from it, mid-match.
  wait_until 100 bash -c "(( \$(timeout 5 redis-cli -p $replica XRANGE kumite:h1 - + | grep -c '^snapshot\$') >= 2 ))" ||
    fail "the host's snapshot of frame 150 never reached the replica"
  kill -0 "$host_pid" 2>/dev/null || fail "the match ended before the late spectator joined (nothing to join mid-match)"
  spawn rlate 200 "$kumite" spectate "redis://127.0.0.1:$replica/h1" --headless --json "$scratch/rlate.json" \
    --record "$scratch/rlate.kmr" --data "$data"
  rlate_pid=$spawned
  end_match h
  wait_pid "$rlate_pid"
  [[ $rc -eq 0 ]] || fail "the mid-match Redis spectator exited $rc: $(tail -n 3 "$scratch/rlate.err")"
  same_as_players rlate "joining the replica mid-match"
  [[ $(json "$scratch/rlate.json" .first_frame) -ge 150 ]] || fail "the mid-match spectator started at frame $(json "$scratch/rlate.json" .first_frame)"
  wait_pid "$espec_pid"
  [[ $rc -eq 0 ]] || fail "the ENet spectator exited $rc: $(tail -n 3 "$scratch/espec.err")"
  wait_pid "$rspec_pid"
  [[ $rc -eq 0 ]] || fail "the Redis spectator exited $rc: $(tail -n 3 "$scratch/rspec.err")"
  same_as_players espec "ENet, re-publishing"
  same_as_players rspec "on the replica of the host's stream"
  grep -q 'watched to the end, the players agreed' "$scratch/rspec.out" || fail "replica summary: $(cat "$scratch/rspec.out")"
  [[ $(json "$scratch/rspec.json" .desyncs) == 0 ]] || fail "the Redis spectator's hashes differed"
  [[ $(json "$scratch/rspec.json" .hashes_checked) -ge 9 ]] || fail "the Redis spectator checked too few hashes"
  grep -q "redis: published [0-9]* entries to redis://127.0.0.1:$primary/h1" "$scratch/h-host.err" ||
    fail "the host did not say it published: $(grep redis "$scratch/h-host.err")"
  n=$(snapshots "$primary" h1)
  [[ $n -ge 2 ]] || fail "the host's stream holds $n snapshots (one every 150 frames wanted)"
  # A late reader of the re-published stream starts from its latest snapshot.
  timeout 60 "$kumite" spectate "redis://127.0.0.1:$replica/h2" --headless --data "$data" >"$scratch/late.out" 2>"$scratch/late.err" ||
    fail "the spectator of the re-published stream exited $?: $(tail -n 3 "$scratch/late.err")"
  same_as_players late "on the re-published stream"
  # Both streams and the three records (one from the frame-150 snapshot on) re-simulate to the
  # players' final line, every hash agreeing.
  for src in "redis://127.0.0.1:$replica/h1" "redis://127.0.0.1:$primary/h2" "$scratch/rspec.kmr" "$scratch/espec.kmr" "$scratch/rlate.kmr"; do
    timeout 120 "$kumite" replay "$src" --headless --quiet --data "$data" >"$scratch/v.out" 2>"$scratch/v.err"
    rc=$?
    [[ $rc -eq 0 ]] || fail "kumite replay $src --headless exited $rc: $(cat "$scratch/v.out" "$scratch/v.err")"
    [[ $(last_line v) == "$players" ]] || fail "kumite replay $src: '$(last_line v)', the players: '$players'"
    grep -q 'every recorded hash and snapshot agrees' "$scratch/v.out" || fail "kumite replay $src: $(cat "$scratch/v.out")"
    grep -q 'reached exactly' "$scratch/v.out" || fail "kumite replay $src did not reach the recorded end: $(cat "$scratch/v.out")"
    echo "kumite replay $src --headless:"
    cat "$scratch/v.out"
  done
  echo "players: $players"
  grep redis "$scratch/h-host.err" "$scratch/espec.err"
  cat "$scratch/rspec.out" "$scratch/espec.out"
  ;;

host-kill)
  redis_start primary
  start_host hk 450 --spectator-delay 0.5 --publish "redis://127.0.0.1:$primary/hk"
  start_joiner hk 450
  wait_until 100 bash -c "timeout 5 redis-cli -p $primary XRANGE kumite:hk - + | grep -q '^frames\$'" || fail "no frames reached Redis"
  redis_kill "$primary"
  wait_until 60 grep -q 'the match goes on' "$scratch/hk-host.err" || fail "the outage was not logged: $(cat "$scratch/hk-host.err")"
  kill -0 "$host_pid" 2>/dev/null || fail "the match ended before Redis came back (nothing tested after the restart)"
  redis_restart "$primary"
  end_match hk
  [[ $players == frame=450\ * ]] || fail "the match did not play its 450 frames: '$players'"
  grep -q 'end: frame_limit (both peers agree on the final state)' "$scratch/hk-host.out" || fail "host summary: $(cat "$scratch/hk-host.out")"
  n=$(grep -c 'the match goes on' "$scratch/hk-host.err")
  [[ $n -eq 1 ]] || fail "the outage was logged $n times"
  grep -q 'again' "$scratch/hk-host.err" || fail "the host never said it publishes again: $(grep redis "$scratch/hk-host.err")"
  timeout 60 "$kumite" spectate "redis://127.0.0.1:$primary/hk" --headless --data "$data" >"$scratch/after.out" 2>"$scratch/after.err" ||
    fail "the spectator after the restart exited $?: $(cat "$scratch/after.err")"
  same_as_players after "after the restart"
  echo "players: $players"
  grep redis "$scratch/hk-host.err"
  ;;

window)
  # shellcheck source=../client/xvfb.sh
  source "$here/client/xvfb.sh"
  start_xvfb "$scratch"
  xrc=$?
  [[ -n ${xvfb_pid:-} ]] && pids+=("$xvfb_pid")
  [[ $xrc -eq 0 ]] || exit "$xrc"  # 77: skipped without Xvfb
  export XDG_DATA_HOME=$scratch/xdg  # the window keeps what it watched in the replays folder: here, not in $HOME
  redis_start primary
  redis_start replica "$primary"
  start_host w 450 --spectator-delay 0.5 --publish "redis://127.0.0.1:$primary/w1"
  printf 'frame 60 report\nframe 120 report\n' >"$scratch/spec.txt"
  spawn w-spec 200 "$kumite" spectate "redis://127.0.0.1:$replica/w1" --from-start --frames 150 --script "$scratch/spec.txt" \
    --screenshot "$scratch/redis-spectator.png" --mute --size 960x540 --json "$scratch/w-spec.json" --data "$data"
  spec_pid=$spawned
  start_joiner w 450
  end_match w
  wait_pid "$spec_pid"
  [[ $rc -eq 0 ]] || fail "the spectator window exited $rc: $(tail -n 4 "$scratch/w-spec.err")"
  grep -Eq 'script frame=1[2-4][0-9] ' "$scratch/w-spec.out" || fail "the window did not reach frame 120: $(cat "$scratch/w-spec.out")"
  [[ $(json "$scratch/w-spec.json" '.names | join(",")') == H,J ]] || fail "the window did not learn the players' names: $(cat "$scratch/w-spec.json")"
  [[ -s $scratch/redis-spectator.png ]] || fail "the screenshot is missing"
  ls "$XDG_DATA_HOME"/kumite/replays/*.kmr >/dev/null 2>&1 || fail "the window kept no replay: $(grep -i replay "$scratch/w-spec.err")"
  if [[ -n $probe && -s $scratch/redis-spectator.png ]]; then
    # Both fighters drawn (the host's in the player colour, the joiner's in the opponent's).
    p=$("$probe" "$scratch/redis-spectator.png" shade 232 206 150 40 150 90 810 490)
    o=$("$probe" "$scratch/redis-spectator.png" shade 64 104 196 40 150 90 810 490)
    echo "Redis spectator screenshot: $p player-coloured, $o opponent-coloured pixels"
    [[ ${p:-0} -gt 500 && ${o:-0} -gt 500 ]] || fail "the screenshot does not show both fighters ($p, $o)"
  fi
  cat "$scratch/w-spec.out" "$scratch/w-spec.err"
  if [[ -n ${KUMITE_KEEP_SCREENSHOTS:-} ]]; then cp "$scratch"/*.png "$KUMITE_KEEP_SCREENSHOTS"/; fi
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
  timeout 10 "$kumite" spectate "redis://127.0.0.1:$primary/none" --headless --size 640x360 --data "$data" >"$scratch/win.out" 2>"$scratch/win.err"
  [[ $? -eq 2 ]] && grep -q 'is a window option' "$scratch/win.err" || fail "a window option with --headless: $(cat "$scratch/win.err")"
  timeout 10 "$kumite" spectate "redis://127.0.0.1:$primary/a" --headless --publish "redis://127.0.0.1:$primary/a" --data "$data" \
    >"$scratch/loop.out" 2>"$scratch/loop.err"
  [[ $? -eq 2 ]] && grep -q 'is the stream being watched' "$scratch/loop.err" || fail "re-publishing to its source: $(cat "$scratch/loop.err")"
  # kumite replay of a stream that is not there: exit 1 with the reason.
  timeout 20 "$kumite" replay "redis://127.0.0.1:$primary/none" --headless --timeout-ms 1000 --data "$data" >"$scratch/r.out" 2>"$scratch/r.err"
  rc=$?
  [[ $rc -eq 1 ]] && grep -q 'nothing read for' "$scratch/r.err" || fail "replaying a missing stream: exit $rc: $(cat "$scratch/r.err")"
  timeout 10 "$kumite" replay "redis://127.0.0.1:$primary/none" --data "$data" >"$scratch/r.out" 2>"$scratch/r.err"
  [[ $? -eq 2 ]] && grep -q 'kumite spectate redis://' "$scratch/r.err" || fail "a replay window of a stream: $(cat "$scratch/r.err")"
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
