#!/usr/bin/env bash
# The host's window shows what to tell the friend, with a Copy button per command: under
# Xvfb, a real `kumite host` asks a STUN server on loopback (coturn, started here on a free
# port) for its address, shows the match code it makes of the answer, and its Copy button
# puts the command on the clipboard (read back in the same process by the script's report).
# Nothing leaves the machine: no port mapping, STUN on 127.0.0.1 only.
# Usage: invite_window_test.sh KUMITE_BINARY DATA_DIR
set -u
kumite=$1
data=$2
scratch=$(mktemp -d)
xvfb_pid="" turn_pid=""
trap '[[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null; [[ -n $turn_pid ]] && kill "$turn_pid" 2>/dev/null; rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
command -v turnserver >/dev/null || { echo "SKIP: no turnserver (Debian: coturn)"; exit 77; }
# shellcheck source=xvfb.sh
source "$(dirname "$0")/xvfb.sh"
start_xvfb "$scratch" || exit $?
export XDG_CONFIG_HOME=$scratch/config XDG_DATA_HOME=$scratch/xdg KUMITE_NO_DISCOVERY=1
field() { grep -o " $2=[^ ]*" <<<"$1" | head -1 | cut -d= -f2; }  # field LINE NAME
free_udp_port() {
  local p
  for _ in $(seq 50); do
    p=$((20000 + RANDOM % 30000))
    ss -lun | grep -q ":$p\b" || { echo "$p"; return; }
  done
  return 1
}
stun_port=$(free_udp_port) && host_port=$(free_udp_port) || { fail "no free UDP port"; exit 1; }
turnserver -c /dev/null --stun-only --no-cli --no-tls --no-dtls --no-auth --listening-ip 127.0.0.1 --listening-port "$stun_port" \
  --log-file stdout --simple-log --no-stdout-log --pidfile "$scratch/turn.pid" --userdb "$scratch/turndb" >"$scratch/turn.log" 2>&1 &
turn_pid=$!
for _ in $(seq 50); do ss -lun | grep -q "127.0.0.1:$stun_port\b" && break; sleep 0.1; done
ss -lun | grep -q "127.0.0.1:$stun_port\b" || { fail "coturn did not start: $(cat "$scratch/turn.log")"; exit 1; }

# The window waits for a joiner (its script clock stands still: "wait invite" holds the script
# until the match code is shown); the script reads the panel, clicks each Copy button (960x540,
# s = 0.75: client/invite.cpp's layout, checked against the report) and reads the clipboard.
copy=("705 213" "705 243" "705 273")
{
  echo "frame 0 wait invite"
  echo "frame 0 report"
  echo "frame 0 screenshot $scratch/invite.png"
  for b in "${copy[@]}"; do echo "frame 0 click left $b"; echo "frame 0 report"; done
  echo "frame 0 quit"
} >"$scratch/s.txt"
timeout 120 "$kumite" host --port "$host_port" --no-port-mapping --stun "127.0.0.1:$stun_port" --data "$data" --mute --size 960x540 \
  --script "$scratch/s.txt" >"$scratch/h.out" 2>"$scratch/h.err"
rc=$?
# The window closed before anyone joined: 130, a host quit before a match (peer_main's exit codes), never a crash or a hang.
[[ $rc -eq 130 ]] || fail "the host window ended with $rc: $(cat "$scratch/h.err")"
mapfile -t inv < <(grep '^script .* invite=' "$scratch/h.out")
[[ ${#inv[@]} -ge 2 ]] || fail "no invitation reported: $(cat "$scratch/h.out" "$scratch/h.err")"
first=${inv[0]}
[[ $(field "$first" invite) == 1 ]] || fail "the invitation panel did not show: $first"
[[ $(field "$first" clipboard) == - ]] || fail "the clipboard held something before any Copy: $first"
commands=$(field "$first" invite_commands)
code=$(grep -o 'kumite_join_[0-9A-Za-z]\{4\}-[0-9A-Za-z]\{4\}-[0-9A-Za-z]\{4\}_--code-out' <<<"$commands")
[[ -n $code ]] || fail "no match code to tell the friend: $commands"
printed=$(grep -o 'kumite join [0-9A-Za-z-]* --code-out' "$scratch/h.err" | head -1)
[[ ${printed// /_} == "$code" ]] || fail "the window's code ($code) is not the one kumite host printed ($printed)"
buttons=$(field "$first" invite_buttons)
n=$(tr ';' '\n' <<<"$commands" | wc -l)
for ((i = 0; i < n; i++)); do
  want=$(tr ';' '\n' <<<"$commands" | sed -n "$((i + 1))p")
  [[ ";$buttons;" == *";copy$((i + 1))@${copy[$i]/ /,};"* ]] || fail "Copy $((i + 1)) is not where the test clicks: $buttons"
  got=$(field "${inv[$((i + 1))]}" clipboard)
  [[ $got == "$want" ]] || fail "after Copy $((i + 1)) the clipboard holds '$got', wanted '$want'"
done
grep -q "^invite: copied ${code//_/ }$" "$scratch/h.out" || fail "the code's Copy said nothing: $(grep '^invite:' "$scratch/h.out")"
echo "invitation: $commands; copied: $(grep -c '^invite: copied' "$scratch/h.out") command(s)"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
