#!/usr/bin/env bash
# Spectators with real processes over 127.0.0.1: a headless host and joiner (AI level 1, one
# planner generation, one thread) and headless `kumite spectate` processes. Every host
# listens on port 0 (the port is read from its log) and every process is bounded in time.
# Usage: spectate_test.sh CASE KUMITE DATA_DIR [PNG_PROBE]
#   CASE: follow many frozen window (window: exit 77, skipped, without Xvfb)
set -u
case_name=$1 kumite=$2 data=$3 probe=${4:-}
scratch=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null; kill -9 "$p" 2>/dev/null; done  # only ours, by pid
  wait 2>/dev/null
  rm -rf "$scratch"
}
trap cleanup EXIT
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
here=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../match_fixture.sh
source "$here/match_fixture.sh"  # spawn, wait_for, start_host, start_joiner, spectator, end_match, ...

case $case_name in
follow)
  # A spectator from the start and one joining after frame 300 of a 600-frame match both end
  # with the players' final line, in sync (the host's hashes all matched theirs).
  start_host a 600
  spectator full
  full_pid=$spectator_pid
  spectator early --frames 300  # leaves after frame 300: the late one joins after that
  early_pid=$spectator_pid
  start_joiner a 600
  wait_pid "$early_pid"
  [[ $rc -eq 0 ]] || fail "the early spectator exited $rc: $(tail -n 3 "$scratch/early.err")"
  spectator late
  late_pid=$spectator_pid
  end_match a
  for s in full late; do
    eval "wait_pid \$${s}_pid"
    [[ $rc -eq 0 ]] || fail "the $s spectator exited $rc: $(tail -n 3 "$scratch/$s.err")"
    same_as_players "$s" "$s"
  done
  [[ $(json "$scratch/full.json" .first_frame) == 0 ]] || fail "the full spectator did not start at frame 0"
  first=$(json "$scratch/late.json" .first_frame)
  [[ $first -ge 300 ]] || fail "the late spectator started at frame $first, not after frame 300"
  for s in full late; do
    [[ $(json "$scratch/$s.json" .desyncs) == 0 ]] || fail "$s: a host hash differed from its state"
    [[ $(json "$scratch/$s.json" .hashes_checked) -ge 9 ]] || fail "$s: only $(json "$scratch/$s.json" .hashes_checked) hash checks"
  done
  grep -q "spectator 'late' is watching" "$scratch/a-host.err" || fail "the host did not log the late spectator"
  echo "players: $players"
  for s in full late; do echo "$s:"; cat "$scratch/$s.out"; done
  grep 'spectators:' "$scratch/a-host.out"
  ;;

many)
  # 16 spectators at once, at 1.0x; a 17th is refused: the host is full. Every one ends with
  # the players' line; the upload per spectator is printed.
  start_host m 450 --max-spectators 16
  for i in $(seq 1 16); do
    spectator "s$i"
    eval "s${i}_pid=$spectator_pid"
  done
  for i in $(seq 1 100); do
    [[ $(grep -c 'is watching from' "$scratch/m-host.err") -ge 16 ]] && break
    sleep 0.1
  done
  timeout 20 "$kumite" spectate "127.0.0.1:$host_port" --headless --name s17 --data "$data" >"$scratch/s17.out" 2>"$scratch/s17.err"
  rc17=$?
  [[ $rc17 -eq 5 ]] && grep -q 'refused by the host: the host is full: 16 spectators are watching (at most 16)' "$scratch/s17.err" ||
    fail "the 17th spectator was not refused as it should be ($rc17): $(cat "$scratch/s17.err")"
  start_joiner m 450
  end_match m
  for i in $(seq 1 16); do
    eval "wait_pid \$s${i}_pid"
    [[ $rc -eq 0 ]] || fail "spectator s$i exited $rc"
    same_as_players "s$i" "16 spectators"
  done
  grep 'spectators:' "$scratch/m-host.out" || fail "the host printed no spectator line"
  grep -q 'spectators: 16 served (16 at once at most), 0 dropped' "$scratch/m-host.out" || fail "the host did not serve all 16"
  echo "download per spectator, measured on each spectator's socket (ENet's headers included), kB/s:"
  for i in $(seq 1 16); do printf ' %s' "$(awk -v b="$(json "$scratch/s$i.json" .bytes_in_per_s)" 'BEGIN { printf "%.2f", b / 1000 }')"; done
  echo
  ;;

frozen)
  # A spectator frozen with SIGSTOP stalls no one: the host drops it (it stopped
  # acknowledging) and the players finish as they would without it; a second spectator keeps
  # watching to the end.
  start_host f 450
  spectator ice
  ice_pid=$spectator_pid
  spectator fine
  fine_pid=$spectator_pid
  start_joiner f 450
  wait_for "$scratch/ice.err" 'watching' >/dev/null || fail "the frozen-to-be spectator never watched"
  sleep 2
  kill -STOP "$ice_pid"
  start=$SECONDS
  end_match f
  took=$((SECONDS - start))
  kill -CONT "$ice_pid"
  wait_pid "$fine_pid"
  same_as_players fine "frozen neighbour"
  # Dropped by the stream's own bound (nothing acknowledged for 2 s), or, whichever comes
  # first, by ENet's timeout: either way with a message, and the players never waited.
  grep -Eq "dropped spectator 'ice': it fell behind|spectator 'ice' left \(it stopped answering\)" "$scratch/f-host.err" ||
    fail "the host did not drop the frozen spectator: $(grep -i spectator "$scratch/f-host.err")"
  [[ $took -le 60 ]] || fail "the players took $took s after the freeze"
  stalls=$(grep -Eo 'lockstep: [0-9]+ stalls' "$scratch/f-host.out" | grep -Eo '[0-9]+')
  echo "the players finished ${took} s after the freeze; the host's stalls: $stalls"
  grep -i "spectator" "$scratch/f-host.err"
  cat "$scratch/f-host.out"
  ;;

window)
  # Networked windows on a private Xvfb, driven by --script: a click on the opponent's head in
  # the host's window becomes a punch the joiner's window reports as the opponent's task; a
  # spectator window shows the match and writes its screenshot.
  # shellcheck source=../client/xvfb.sh
  source "$here/client/xvfb.sh"
  start_xvfb "$scratch"
  xrc=$?
  [[ -n ${xvfb_pid:-} ]] && pids+=("$xvfb_pid")
  [[ $xrc -eq 0 ]] || exit "$xrc"  # 77: skipped without Xvfb
  export XDG_DATA_HOME=$scratch/xdg  # the windows keep their matches in the replays folder: here, not in $HOME
  # A loaded machine draws these windows slowly (llvmpipe): a long timeout, so a window busy
  # drawing is not taken for a lost peer.
  win=(--generations 1 --threads 1 --mute --size 640x360 --timeout-ms 30000 --data "$data")
  # The click is repeated (a punch task lasts about half a second, and a loaded machine may
  # draw the joiner's window only a few times in that time).
  printf 'frame 45 click left head\nframe 46 report\nframe 200 report\n' >"$scratch/host.txt"
  for f in 60 75 90 105; do echo "frame $f click left head" >>"$scratch/host.txt"; done
  : >"$scratch/join.txt"
  for f in $(seq 46 150); do echo "frame $f report" >>"$scratch/join.txt"; done
  printf 'frame 150 report\n' >"$scratch/spec.txt"
  spawn w-host 200 "$kumite" host --port 0 --bind 127.0.0.1 --name Hana --speed 1.0 --frames 240 --spectator-delay 1 \
    --script "$scratch/host.txt" --screenshot "$scratch/host.png" "${win[@]}"
  host_pid=$spawned
  host_port=$(wait_for "$scratch/w-host.err" 'UDP port [0-9]+' 60 | grep -Eo '[0-9]+$')
  [[ -n $host_port ]] || { fail "the host window never said its port: $(cat "$scratch/w-host.err")"; exit 1; }
  spawn w-spec 200 "$kumite" spectate "127.0.0.1:$host_port" --name Sam --frames 150 --script "$scratch/spec.txt" \
    --screenshot "$scratch/spectator.png" --mute --size 960x540 --timeout-ms 30000 --data "$data"
  spec_pid=$spawned
  # The joiner starts once the spectator is in: a window that starts slowly (a cold font cache,
  # a loaded machine) would otherwise join after the frames where the counts are checked.
  wait_for "$scratch/w-host.err" 'is watching' 90 >/dev/null ||
    fail "the spectator window never joined: $(tail -n 4 "$scratch/w-spec.err" "$scratch/w-host.err")"
  spawn w-join 200 "$kumite" join "127.0.0.1:$host_port" --name Jo --ai 1 --frames 240 --script "$scratch/join.txt" "${win[@]}"
  join_pid=$spawned
  wait_pid "$join_pid"
  jrc=$rc
  wait_pid "$host_pid"
  [[ $rc -eq 0 && $jrc -eq 0 ]] || fail "window exits: host $rc joiner $jrc: $(tail -n 4 "$scratch/w-host.err" "$scratch/w-join.err")"
  wait_pid "$spec_pid"
  [[ $rc -eq 0 ]] || fail "the spectator window exited $rc: $(tail -n 4 "$scratch/w-spec.err")"
  grep -m1 'script frame=46 ' "$scratch/w-host.out" | grep -Eq 'left=punch:head' ||
    fail "the host's click did not give its left hand a head punch: $(head -n 2 "$scratch/w-host.out")"
  seen=$(grep -m1 'opponent_left=punch:head' "$scratch/w-join.out")
  [[ -n $seen ]] || fail "the joiner never saw the host's punch: $(tail -n 3 "$scratch/w-join.out")"
  echo "joiner saw it: $seen"
  grep -Eq 'watching=[1-9]' "$scratch/w-host.out" || fail "the host's window does not count the spectator: $(cat "$scratch/w-host.out")"
  grep -Eq 'watching=[1-9]' "$scratch/w-join.out" || fail "the joiner's window does not count the spectator"
  [[ -s $scratch/spectator.png && -s $scratch/host.png ]] || fail "a screenshot is missing"
  # Every window kept its match in the replays folder without being asked.
  for w in w-host w-join w-spec; do
    kept=$(grep -Eo 'replay kept as .*\.kmr' "$scratch/$w.err" | head -n1 | sed 's/^replay kept as //')
    [[ -n $kept && -s $kept ]] || fail "$w kept no replay: $(grep -i replay "$scratch/$w.err")"
  done
  kept=$(grep -Eo 'replay kept as .*\.kmr' "$scratch/w-host.err" | head -n1 | sed 's/^replay kept as //')
  if [[ -n $kept ]]; then
    timeout 120 "$kumite" replay "$kept" --headless --quiet --data "$data" >"$scratch/kept.out" 2>&1 ||
      fail "the host window's kept replay does not verify: $(cat "$scratch/kept.out")"
  fi
  if [[ -n $probe && -s $scratch/spectator.png ]]; then
    # Both fighters drawn (the host's in the player colour, the joiner's in the opponent's).
    p=$("$probe" "$scratch/spectator.png" shade 232 206 150 40 150 90 810 490)
    o=$("$probe" "$scratch/spectator.png" shade 64 104 196 40 150 90 810 490)
    echo "spectator screenshot: $p player-coloured, $o opponent-coloured pixels"
    [[ ${p:-0} -gt 500 && ${o:-0} -gt 500 ]] || fail "the spectator's screenshot does not show both fighters ($p, $o)"
  fi
  cat "$scratch/w-spec.out" "$scratch/w-host.out" "$scratch/w-join.out"
  if [[ -n ${KUMITE_KEEP_SCREENSHOTS:-} ]]; then cp "$scratch"/*.png "$KUMITE_KEEP_SCREENSHOTS"/; fi
  ;;

*)
  echo "unknown case $case_name"
  exit 2
  ;;
esac

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
