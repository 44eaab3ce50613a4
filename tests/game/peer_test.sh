#!/usr/bin/env bash
# Network play with real processes over 127.0.0.1: headless `kumite host` and `kumite join`
# bots (AI level 1, one planner generation per frame and one thread, so CI stays cheap).
# Every host listens on port 0 and the port it got is read from its log, so parallel runs
# never collide; every process is bounded in time (timeout, or a watchdog for the ones
# started in the background).
# Usage: peer_test.sh CASE KUMITE NETCOND INTRUDER DATA_DIR
#   CASE: play600 perturb netcond mismatch intruders kill
set -u
case_name=$1 kumite=$2 netcond=$3 intruder=$4 data=$5
scratch=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done  # only those still running are ours to end
  wait 2>/dev/null
  rm -rf "$scratch"
}
trap cleanup EXIT
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
bots=(--headless --ai 1 --generations 1 --threads 1)
line='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'

# spawn NAME SECONDS CMD...: runs CMD in the background with stdout/stderr in NAME.out/.err,
# killed after SECONDS; sets spawned (its pid).
spawn() {
  local name=$1 seconds=$2
  shift 2
  "$@" >"$scratch/$name.out" 2>"$scratch/$name.err" &
  spawned=$!
  pids+=("$spawned")
  # The watchdog ends with the process (tail --pid); it kills only on its own timeout.
  (
    timeout "$seconds" tail --pid="$spawned" -f /dev/null
    [[ $? -eq 124 ]] && kill -9 "$spawned"
  ) >/dev/null 2>&1 &
}

# wait_for FILE REGEX [SECONDS]: waits until FILE holds a line matching REGEX; prints the match.
wait_for() {
  local file=$1 regex=$2 seconds=${3:-20} i
  for ((i = 0; i < seconds * 10; i++)); do
    if grep -Eo "$regex" "$file" 2>/dev/null | head -n1 | grep .; then return 0; fi
    sleep 0.1
  done
  return 1
}

# start_host NAME ARGS...: a headless host bot on a free port; sets host_pid and host_port.
start_host() {
  local name=$1
  shift
  spawn "$name" 150 "$kumite" host "${bots[@]}" --port 0 --bind 127.0.0.1 --name H --data "$data" "$@"
  host_pid=$spawned
  host_port=$(wait_for "$scratch/$name.err" 'UDP port [0-9]+' | grep -Eo '[0-9]+$')
  [[ -n $host_port ]] || { fail "$name never said which port it listens on: $(cat "$scratch/$name.err")"; exit 1; }
}

# wait_pid PID: waits for a background process; sets rc.
wait_pid() {
  wait "$1"
  rc=$?
}

# json FILE FILTER: FILTER (jq) applied to the JSON FILE, raw; fails on a file that is not JSON.
json() { jq -r "$2" "$1"; }
last_line() { tail -n1 "$scratch/$1.out"; }

# play_pair NAME FRAMES HOST_ARGS JOIN_ARGS: a host and a joiner, both headless with --frames
# FRAMES, --json and --record.
play_pair() {
  local name=$1 frames=$2 host_args=$3 join_args=$4
  # shellcheck disable=SC2086
  start_host "$name-host" --frames "$frames" --json "$scratch/$name-host.json" --record "$scratch/$name-host.kmr" $host_args
  # shellcheck disable=SC2086
  timeout 150 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$data" --frames "$frames" \
    --json "$scratch/$name-join.json" --record "$scratch/$name-join.kmr" $join_args \
    >"$scratch/$name-join.out" 2>"$scratch/$name-join.err"
  join_rc=$?
  wait_pid "$host_pid"
  host_rc=$rc
  [[ $host_rc -eq 0 ]] || fail "$name: host exited $host_rc: $(cat "$scratch/$name-host.err")"
  [[ $join_rc -eq 0 ]] || fail "$name: joiner exited $join_rc: $(cat "$scratch/$name-join.err")"
  local h j
  h=$(last_line "$name-host")
  j=$(last_line "$name-join")
  [[ $h =~ $line ]] || fail "$name: host's final line has the wrong form: '$h'"
  [[ $h == "$j" ]] || fail "$name: final lines differ: host '$h', joiner '$j'"
  [[ $h == frame=$frames\ * ]] || fail "$name: host did not stop at frame $frames: '$h'"
  # Each side's JSON summary says what its final line says, and both agree on the match.
  local side
  for side in host join; do
    [[ $(json "$scratch/$name-$side.json" '"frame=\(.frame) hash=\(.hash) score=\(.score[0]):\(.score[1])"') == "$h" ]] ||
      fail "$name: the $side's JSON disagrees with its final line '$h': $(cat "$scratch/$name-$side.json")"
    [[ $(json "$scratch/$name-$side.json" '.role == "'"$side"'" and .agreed and (.end == "frame_limit" or .end == "match_over")') == true ]] ||
      fail "$name: the $side's JSON does not say it ended agreed at the frame limit: $(cat "$scratch/$name-$side.json")"
  done
  echo "$name host:"
  cat "$scratch/$name-host.out"
  echo "$name joiner:"
  cat "$scratch/$name-join.out"
}

check_clean() {  # NAME: no desync, no snapshot, on both sides
  local side
  for side in host join; do
    [[ $(json "$scratch/$1-$side.json" .desyncs_detected) == 0 ]] || fail "$1: $side detected a desync"
    [[ $(json "$scratch/$1-$side.json" .snapshots_sent) == 0 ]] || fail "$1: $side sent a snapshot"
    [[ $(json "$scratch/$1-$side.json" .snapshots_received) == 0 ]] || fail "$1: $side received a snapshot"
  done
}

case $case_name in
play600)
  # (a) 600 frames, identical final lines, 0 desyncs, 0 snapshots, records saved.
  play_pair a 600 "" ""
  check_clean a
  [[ $(head -c 4 "$scratch/a-host.kmr") == KMRC ]] || fail "the host's match record is missing"
  ;;

perturb)
  # (b) ε on one joint velocity of the joiner after frame 40: exactly one desync, found within
  # H = 30 frames, corrected by the host's snapshot; the peers end identical.
  play_pair b 240 "" "--debug-perturb 40"
  for side in host join; do
    [[ $(json "$scratch/b-$side.json" .desyncs_detected) == 1 ]] || fail "b: $side did not detect exactly one desync"
    [[ $(json "$scratch/b-$side.json" .desyncs_corrected) == 1 ]] || fail "b: $side did not see it corrected"
  done
  [[ $(json "$scratch/b-host.json" .snapshots_sent) == 1 ]] || fail "b: the host did not send one snapshot"
  [[ $(json "$scratch/b-join.json" .snapshots_received) == 1 ]] || fail "b: the joiner did not load one snapshot"
  found=$(grep -Eo 'desync at frame [0-9]+' "$scratch/b-join.err" | head -n1 | grep -Eo '[0-9]+$')
  [[ -n $found && $found -gt 40 && $found -le 70 ]] || fail "b: desync not found within 30 frames of frame 40 (at '$found')"
  grep -Eq 'differences: .*\.vel(\.[xyz])? \(fighter ' "$scratch/b-join.err" || fail "b: the joiner did not log which fields differed"
  ;;

netcond)
  # (c) 100 ms latency, 20 ms jitter, 5% loss each way through kumite-netcond: in sync, and
  # the input delay rises to cover the round trip.
  cond_start() {
    spawn cond 150 "$netcond" --listen 0 --forward "127.0.0.1:$host_port" --latency 100 --jitter 20 --loss 0.05 --seed 5
    via_port=$(wait_for "$scratch/cond.out" 'listening on [0-9.]+:[0-9]+' | grep -Eo '[0-9]+$')
    [[ -n $via_port ]] || fail "the conditioner did not start: $(cat "$scratch/cond.err")"
  }
  # The conditioner needs the host's port, so it starts between the host and the joiner.
  start_host c-host --frames 300 --json "$scratch/c-host.json"
  cond_start
  timeout 150 "$kumite" join "127.0.0.1:$via_port" "${bots[@]}" --name J --data "$data" --frames 300 \
    --json "$scratch/c-join.json" >"$scratch/c-join.out" 2>"$scratch/c-join.err"
  join_rc=$?
  wait_pid "$host_pid"
  [[ $rc -eq 0 && $join_rc -eq 0 ]] || fail "c: exits host $rc joiner $join_rc: $(cat "$scratch/c-host.err" "$scratch/c-join.err")"
  [[ $(last_line c-host) == "$(last_line c-join)" && $(last_line c-host) =~ $line ]] ||
    fail "c: final lines differ: '$(last_line c-host)' vs '$(last_line c-join)'"
  check_clean c
  for side in host join; do
    rtt=$(json "$scratch/c-$side.json" .rtt_ms.mean)
    d=$(json "$scratch/c-$side.json" .input_delay.final)
    awk -v r="$rtt" 'BEGIN { exit !(r >= 180) }' || fail "c: $side measured a round trip of $rtt ms, expected about 200"
    awk -v d="$d" -v r="$rtt" 'BEGIN { exit !(d * 1000 / 30 >= r) }' || fail "c: $side input delay $d frames does not cover $rtt ms"
    echo "c $side: rtt $rtt ms, input delay $d"
  done
  cat "$scratch/c-host.out" "$scratch/c-join.out"
  ;;

mismatch)
  # (d) a joiner with other game data, and one speaking another protocol version, are refused
  # with the reason shown on both sides.
  cp -r "$data" "$scratch/data"
  sed -Ei 's/^(points_to_win = )([0-9]+)/\1\21/' "$scratch/data/params.kv"
  cmp -s "$data/params.kv" "$scratch/data/params.kv" && fail "d: could not change a value in the copied data"
  start_host d-host
  timeout 30 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$scratch/data" \
    >"$scratch/d-join.out" 2>"$scratch/d-join.err"
  rc=$?
  [[ $rc -eq 5 ]] || fail "d: the mismatched joiner exited $rc, wanted 5"
  grep -q 'refused by the host: the game data differ' "$scratch/d-join.err" || fail "d: joiner shows no reason: $(cat "$scratch/d-join.err")"
  wait_for "$scratch/d-host.err" 'refused 127.0.0.1:[0-9]+: the game data differ' >/dev/null || fail "d: host shows no reason"
  out=$(timeout 30 "$intruder" version "127.0.0.1:$host_port")
  [[ $out == *"protocol version 99"* ]] || fail "d: version 99 was not refused with a reason: $out"
  wait_for "$scratch/d-host.err" 'refused .*protocol version 99' >/dev/null || fail "d: host does not show the version refusal"
  kill -TERM "$host_pid"
  wait_pid "$host_pid"
  cat "$scratch/d-join.err" "$scratch/d-host.err"
  ;;

intruders)
  # (e) while a match runs: a third player is refused, a spectator that sends what only
  # players may send (actions, a snapshot, speed and pause changes, a hash, an ack) is
  # ignored and counted and keeps watching, garbage over
  # ENet and raw UDP garbage are dropped, Actions before a Hello are dropped; the match ends
  # in sync. Then a rogue joiner that sends garbage as the opponent ends its match cleanly.
  intrude() {
    wait_for "$scratch/e-host.err" 'match started' >/dev/null || fail "e: the match did not start"
    timeout 60 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name third --data "$data" \
      >"$scratch/e-third.out" 2>"$scratch/e-third.err"
    third_rc=$?
    "$intruder" garbage "127.0.0.1:$host_port" >"$scratch/e-garbage.out" 2>&1
    garbage_rc=$?
    "$intruder" udp "127.0.0.1:$host_port" >"$scratch/e-udp.out" 2>&1
    "$intruder" early "127.0.0.1:$host_port" >"$scratch/e-early.out" 2>&1
    early_rc=$?
    "$intruder" spectator "127.0.0.1:$host_port" >"$scratch/e-spectator.out" 2>&1
    spectator_rc=$?
  }
  start_host e-host --frames 600 --json "$scratch/e-host.json"
  timeout 150 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$data" --frames 600 \
    --json "$scratch/e-join.json" >"$scratch/e-join.out" 2>"$scratch/e-join.err" &
  join_pid=$!
  pids+=("$join_pid")
  intrude
  wait_pid "$join_pid"
  join_rc=$rc
  wait_pid "$host_pid"
  [[ $rc -eq 0 && $join_rc -eq 0 ]] || fail "e: exits host $rc joiner $join_rc: $(cat "$scratch/e-host.err")"
  [[ $(last_line e-host) == "$(last_line e-join)" && $(last_line e-host) =~ $line ]] ||
    fail "e: final lines differ: '$(last_line e-host)' vs '$(last_line e-join)'"
  check_clean e
  [[ $third_rc -eq 5 ]] && grep -q 'refused by the host: the match is full' "$scratch/e-third.err" ||
    fail "e: the third player was not refused ($third_rc): $(cat "$scratch/e-third.err")"
  [[ $garbage_rc -eq 0 ]] || fail "e: the garbage sender was not dropped: $(cat "$scratch/e-garbage.out")"
  [[ $early_rc -eq 0 ]] || fail "e: Actions before a Hello were not dropped: $(cat "$scratch/e-early.out")"
  [[ $spectator_rc -eq 0 ]] && grep -q 'welcomed as a spectator' "$scratch/e-spectator.out" ||
    fail "e: the rogue spectator was not welcomed, or dropped: $(cat "$scratch/e-spectator.out")"
  for kind in Actions Snapshot Control StateHash Ack; do
    grep -q "ignored $kind from spectator 'intruder'" "$scratch/e-host.err" || fail "e: the host did not log the spectator's $kind once"
  done
  grep -q 'sets the game speed\|pauses the match' "$scratch/e-join.err" && fail "e: the spectator's Control reached the joiner"
  [[ $(json "$scratch/e-host.json" .spectator_ignored) -ge 30 ]] ||
    fail "e: the host counted $(json "$scratch/e-host.json" .spectator_ignored) ignored spectator messages, wanted 30"
  grep -q 'refused .*the match is full' "$scratch/e-host.err" || fail "e: the host did not log the third player"
  grep -q 'dropped .*before its Hello' "$scratch/e-host.err" || fail "e: the host did not log the early sender"
  cat "$scratch/e-host.err" "$scratch/e-third.err" "$scratch/e-garbage.out" "$scratch/e-udp.out" "$scratch/e-spectator.out"

  start_host r-host --record "$scratch/r-host.kmr"
  out=$(timeout 30 "$intruder" rogue "127.0.0.1:$host_port")
  [[ $out == *welcomed*dropped* ]] || fail "r: the rogue joiner was not welcomed, then dropped: $out"
  wait_pid "$host_pid"
  [[ $rc -eq 6 ]] || fail "r: the host exited $rc after undecodable data from its opponent, wanted 6"
  grep -q 'undecodable' "$scratch/r-host.err" || fail "r: the host did not give the reason: $(cat "$scratch/r-host.err")"
  [[ $(head -c 4 "$scratch/r-host.kmr" 2>/dev/null) == KMRC ]] || fail "r: no match record after the protocol error"
  tail -n 3 "$scratch/r-host.err"
  ;;

kill)
  # (f) killing one peer ends the other cleanly, with a message and a saved record: the joiner
  # killed under the host, then the host killed under a joiner.
  for victim in join host; do
    start_host "f$victim-host" --timeout-ms 1500 --record "$scratch/f$victim-host.kmr"
    spawn "f$victim-join" 150 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$data" --timeout-ms 1500 \
      --record "$scratch/f$victim-join.kmr"
    join_pid=$spawned
    wait_for "$scratch/f$victim-host.err" 'match started' >/dev/null || fail "f: the match did not start"
    sleep 2
    if [[ $victim == join ]]; then kill -9 "$join_pid"; survivor=$host_pid side=host; else kill -9 "$host_pid"; survivor=$join_pid side=join; fi
    start=$SECONDS
    wait_pid "$survivor"
    [[ $rc -eq 6 ]] || fail "f: the $side exited $rc after its opponent was killed, wanted 6"
    ((SECONDS - start <= 10)) || fail "f: the $side took $((SECONDS - start)) s to notice"
    grep -q 'stopped answering\|closed the connection' "$scratch/f$victim-$side.err" ||
      fail "f: the $side gave no message: $(cat "$scratch/f$victim-$side.err")"
    [[ $(head -c 4 "$scratch/f$victim-$side.kmr" 2>/dev/null) == KMRC ]] || fail "f: the $side saved no match record"
    [[ $(last_line "f$victim-$side") =~ $line ]] || fail "f: the $side printed no final line"
    grep -q 'end: peer_lost' "$scratch/f$victim-$side.out" || fail "f: the $side's summary does not say peer_lost"
    tail -n 4 "$scratch/f$victim-$side.err"
    cat "$scratch/f$victim-$side.out"
  done
  ;;

*)
  echo "unknown case $case_name"
  exit 2
  ;;
esac

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
