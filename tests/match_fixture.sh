# Networked matches of real `kumite` processes over 127.0.0.1 for bash tests (source this
# file): a headless host and joiner (AI level 1, one planner generation, one thread) and
# headless spectators. Every host listens on port 0 (the port is read from its log) and every
# process is killed after its time. The caller defines: kumite, data, scratch (a folder),
# pids (an array the caller's EXIT trap kills), fail (records a failure).
#
#   start_host NAME FRAMES [HOST_ARGS...]   # NAME-host; sets host_pid, host_port
#   start_joiner NAME FRAMES [JOIN_ARGS...] # NAME-join; sets join_pid
#   spectator NAME [ARGS...]                # a headless ENet spectator; sets spectator_pid
#   end_match NAME                          # waits for both players; sets players (their line)
#   same_as_players NAME WHO                # spectator NAME ended with the players' line

bots=(--headless --ai 1 --generations 1 --threads 1)
line='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'

# spawn NAME SECONDS CMD...: CMD in the background, stdout/stderr in NAME.out/.err, killed
# after SECONDS; sets spawned (the pid of CMD itself, so it can be stopped and waited for).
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

# json FILE FILTER: FILTER (jq) applied to the JSON FILE, raw; fails on a file that is not JSON.
json() { jq -r "$2" "$1"; }
last_line() { tail -n1 "$scratch/$1.out"; }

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
  shift 2
  spawn "$name-join" 200 "$kumite" join "127.0.0.1:$host_port" "${bots[@]}" --name J --data "$data" --frames "$frames" "$@"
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
  local j=$scratch/$1.json  # its --json summary, when it wrote one, says the same
  [[ ! -e $j || $(json "$j" '"frame=\(.frame) hash=\(.hash) score=\(.score[0]):\(.score[1])"') == "$players" ]] ||
    fail "$2: spectator $1's JSON disagrees with the players' line '$players': $(cat "$j")"
}
