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
bots=(--headless --ai 1 --generations 1 --threads 1)
line='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'

# spawn NAME SECONDS CMD...: CMD in the background, stdout/stderr in NAME.out/.err, killed
# after SECONDS; sets spawned.
spawn() {
  local name=$1 seconds=$2
  shift 2
  "$@" >"$scratch/$name.out" 2>"$scratch/$name.err" &
  spawned=$!
  pids+=("$spawned")
  (
    timeout "$seconds" tail --pid="$spawned" -f /dev/null
    [[ $? -eq 124 ]] && kill -9 "$spawned"
  ) >/dev/null 2>&1 &
}

wait_for() {  # FILE REGEX [SECONDS]: prints the first match once FILE has one
  local file=$1 regex=$2 seconds=${3:-20} i
  for ((i = 0; i < seconds * 10; i++)); do
    if grep -Eo "$regex" "$file" 2>/dev/null | head -n1 | grep .; then return 0; fi
    sleep 0.1
  done
  return 1
}

wait_pid() {
  wait "$1"
  rc=$?
}

json_number() { grep -Eo "\"$2\": -?[0-9.e+]+" "$1" | head -n1 | grep -Eo -- '-?[0-9.e+]+$'; }
last_line() { tail -n1 "$scratch/$1.out"; }

# start_match NAME FRAMES HOST_ARGS...: host NAME-host and joiner NAME-join in the background;
# sets host_pid, join_pid, host_port. The joiner starts once the caller calls start_joiner.
start_host() {
  local name=$1 frames=$2
  shift 2
  spawn "$name-host" 200 "$kumite" host "${bots[@]}" --port 0 --bind 127.0.0.1 --name H --data "$data" --frames "$frames" \
    --json "$scratch/$name-host.json" "$@"
  host_pid=$spawned
  host_port=$(wait_for "$scratch/$name-host.err" 'UDP port [0-9]+' | grep -Eo '[0-9]+$')
  [[ -n $host_port ]] || { fail "$name: the host never said its port: $(cat "$scratch/$name-host.err")"; exit 1; }
}
start_joiner() {
  local name=$1 frames=$2
  spawn "$name-join" 200 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$data" --frames "$frames"
  join_pid=$spawned
}
spectator() {  # NAME ARGS...: a headless spectator of the current host
  local name=$1
  shift
  spawn "$name" 200 "$kumite" spectate "127.0.0.1:$host_port" --headless --name "$name" --data "$data" --json "$scratch/$name.json" "$@"
  spectator_pid=$spawned
}
end_match() {  # NAME: waits for both players; checks exits and equal final lines
  wait_pid "$join_pid"
  local jrc=$rc
  wait_pid "$host_pid"
  [[ $rc -eq 0 && $jrc -eq 0 ]] || fail "$1: exits host $rc joiner $jrc: $(tail -n 5 "$scratch/$1-host.err")"
  players=$(last_line "$1-host")
  [[ $players =~ $line && $players == "$(last_line "$1-join")" ]] ||
    fail "$1: the players' final lines differ: '$players' vs '$(last_line "$1-join")'"
}
same_as_players() {  # NAME WHO: spectator NAME ended with the players' line
  local s
  s=$(last_line "$1")
  [[ $s == "$players" ]] || fail "$2: spectator $1 ended with '$s', the players with '$players': $(tail -n 3 "$scratch/$1.err")"
}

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
  [[ $(json_number "$scratch/full.json" first_frame) == 0 ]] || fail "the full spectator did not start at frame 0"
  first=$(json_number "$scratch/late.json" first_frame)
  [[ $first -ge 300 ]] || fail "the late spectator started at frame $first, not after frame 300"
  for s in full late; do
    [[ $(json_number "$scratch/$s.json" desyncs) == 0 ]] || fail "$s: a host hash differed from its state"
    [[ $(json_number "$scratch/$s.json" hashes_checked) -ge 9 ]] || fail "$s: only $(json_number "$scratch/$s.json" hashes_checked) hash checks"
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
  for i in $(seq 1 16); do printf ' %s' "$(awk -v b="$(json_number "$scratch/s$i.json" bytes_in_per_s)" 'BEGIN { printf "%.2f", b / 1000 }')"; done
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
  if ! command -v Xvfb >/dev/null; then
    echo "SKIP: Xvfb is not installed (Debian: xvfb)"
    exit 77
  fi
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$scratch/display" 2>"$scratch/xvfb.err" &
  pids+=($!)
  for _ in $(seq 100); do
    [[ -s $scratch/display ]] && break
    sleep 0.1
  done
  [[ -s $scratch/display ]] || { fail "Xvfb did not start: $(cat "$scratch/xvfb.err")"; exit 1; }
  export DISPLAY=":$(head -1 "$scratch/display")"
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
