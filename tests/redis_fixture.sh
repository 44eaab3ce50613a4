# Real redis-server processes for bash tests (source this file), the shell twin of
# tests/redis/redis_fixture.h: each server listens on a free 127.0.0.1 port, keeps nothing on
# disk (--save '' --appendonly no), lives in its own scratch folder, and is stopped by
# redis_stop_all, which the caller's EXIT trap must run (redis_fixture_trap sets that up).
# Every wait is bounded.
#
#   source tests/redis_fixture.sh
#   redis_fixture_trap
#   redis_start primary                    # sets $primary to its port
#   redis_start replica "$primary"         # a replica of it, link up
# (not primary=$(redis_start): a command substitution is a subshell, which would lose track
# of the server.)
#   ... redis://127.0.0.1:$replica/match ...
#   redis_kill "$primary"; redis_restart "$primary"

_redis_root=${_redis_root:-$(mktemp -d "${TMPDIR:-/tmp}/kumite-redis-sh.XXXXXX")}
declare -gA _redis_pid=() _redis_replicaof=()

# A TCP port on 127.0.0.1 that was free a moment ago.
redis_free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'
}

# Waits (at most 10 s) until the server on port $1 answers; for a replica, until its link is up.
_redis_wait_ready() {
  local port=$1 want=PONG probe=ping
  if [[ -n ${_redis_replicaof[$port]:-} ]]; then want=master_link_status:up probe="info replication"; fi
  for _ in $(seq 200); do
    if ! kill -0 "${_redis_pid[$port]}" 2>/dev/null; then
      echo "redis_fixture: redis-server on port $port exited:" >&2
      cat "$_redis_root/$port/redis.log" >&2
      return 1
    fi
    # shellcheck disable=SC2086
    timeout 1 redis-cli -h 127.0.0.1 -p "$port" $probe 2>/dev/null | grep -q "$want" && return 0
    sleep 0.05
  done
  echo "redis_fixture: redis-server on port $port not ready after 10 s" >&2
  return 1
}

_redis_launch() {
  local port=$1 dir=$_redis_root/$1
  mkdir -p "$dir"
  local args=(--port "$port" --bind 127.0.0.1 --save '' --appendonly no --dir "$dir" --logfile "$dir/redis.log"
              --daemonize no --protected-mode yes)
  [[ -n ${_redis_replicaof[$port]:-} ]] && args+=(--replicaof 127.0.0.1 "${_redis_replicaof[$port]}")
  redis-server "${args[@]}" >/dev/null 2>&1 &
  _redis_pid[$port]=$!
  _redis_wait_ready "$port"
}

# Starts a server (a replica of the server on port $2 if given) and stores its port in the
# variable named $1.
redis_start() {
  local port
  port=$(redis_free_port)
  _redis_replicaof[$port]=${2:-}
  _redis_launch "$port" || return 1
  printf -v "$1" '%s' "$port"
}

# Kills the server on port $1 at once (SIGKILL), as a crash would.
redis_kill() {
  local pid=${_redis_pid[$1]:-}
  [[ -n $pid ]] || return 0
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  _redis_pid[$1]=
}

# Stops the server on port $1 (SIGTERM, SIGKILL after 3 s).
redis_stop() {
  local pid=${_redis_pid[$1]:-}
  [[ -n $pid ]] || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 60); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
  kill -KILL "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  _redis_pid[$1]=
}

# Starts the server on port $1 again, empty.
redis_restart() {
  redis_stop "$1"
  _redis_launch "$1"
}

# Stops every server this shell started and removes their folders.
redis_stop_all() {
  local port
  for port in "${!_redis_pid[@]}"; do redis_stop "$port"; done
  rm -rf "$_redis_root"
}

# Makes the EXIT trap stop every server (keeping a trap the caller set before).
redis_fixture_trap() {
  local previous
  previous=$(trap -p EXIT | sed -E "s/^trap -- '(.*)' EXIT$/\1/")
  # shellcheck disable=SC2064
  trap "redis_stop_all; ${previous:-:}" EXIT
}
