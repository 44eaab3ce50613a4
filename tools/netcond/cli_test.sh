#!/usr/bin/env bash
# Smoke test of the kumite-netcond command line: help, usage errors (exit 2), a short run
# that relays datagrams and writes its JSON summary, and a clean stop on SIGTERM.
# usage: cli_test.sh PATH/TO/kumite-netcond
set -u
NETCOND=$1
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$NETCOND" --help | grep -q -- "--forward" || fail "--help does not list --forward"
for args in "--listen 0" "--listen 0 --forward 127.0.0.1 --bogus" "--listen 0 --forward 127.0.0.1 --loss 1.5" \
            "--listen 70000 --forward 127.0.0.1" "--listen 0 --forward 127.0.0.1:0" "--listen 0 --forward 127.0.0.1 --latency x" \
            "--listen 0 --forward 127.0.0.1 --seed -3" "--listen 0 --forward 127.0.0.1 --duration 0"; do
  "$NETCOND" $args >/dev/null 2>"$DIR/err"
  rc=$?
  [ $rc -eq 2 ] || fail "'$args' exited $rc, expected 2"
  grep -q "kumite-netcond:" "$DIR/err" || fail "'$args' printed no message"
done

# Waits (at most 5 s) for the "listening on ADDR:PORT" line and prints PORT.
listen_port() {
  for _ in $(seq 50); do
    port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\),.*/\1/p' "$1")
    [ -n "$port" ] && { echo "$port"; return 0; }
    sleep 0.1
  done
  return 1
}

"$NETCOND" --listen 0 --forward 127.0.0.1:9 --duration 1.5 --latency 2.5 --loss 0.0123456789012345 --seed 7 --json "$DIR/s.json" >"$DIR/out" 2>&1 &
PID=$!
PORT=$(listen_port "$DIR/out") || fail "no listening line: $(cat "$DIR/out")"
for i in 1 2 3; do echo "datagram $i" >"/dev/udp/127.0.0.1/$PORT"; done
wait $PID || fail "timed run exited $?"
grep -q "to server: in 3 " "$DIR/out" || fail "summary does not count 3 datagrams: $(cat "$DIR/out")"
# The JSON summary (parsed with jq): the same counts, where it listened, and the faults as
# given, to the last digit.
jq -e '.to_server.in == 3 and .to_client.in == 0 and .listen == "127.0.0.1:'"$PORT"'" and .forward == "127.0.0.1:9" and .blackouts == 0' "$DIR/s.json" >/dev/null ||
  fail "JSON summary: $(cat "$DIR/s.json")"
jq -e '.faults == {"latency_ms": 2.5, "jitter_ms": 0, "loss": 0.0123456789012345, "duplicate": 0, "reorder": 0, "reorder_delay_ms": .faults.reorder_delay_ms, "seed": 7}' "$DIR/s.json" >/dev/null ||
  fail "JSON faults are not the ones given: $(cat "$DIR/s.json")"

"$NETCOND" --listen 0 --forward 127.0.0.1:9 --latency 20 >"$DIR/out2" 2>&1 &
PID=$!
listen_port "$DIR/out2" >/dev/null || fail "no listening line"
kill -TERM $PID
wait $PID || fail "SIGTERM run exited $?"
grep -q "mean added delay" "$DIR/out2" || fail "no summary after SIGTERM"
# Blackouts: --blackout-at needs --blackout-for; a timed one and a signalled one both drop
# every datagram while they last and are counted.
"$NETCOND" --listen 0 --forward 127.0.0.1 --blackout-at 1 >/dev/null 2>"$DIR/err"
[ $? -eq 2 ] || fail "--blackout-at without --blackout-for was accepted"
# Waits (at most 10 s) until FILE holds a line matching REGEX.
wait_line() {
  for _ in $(seq 100); do
    grep -q "$2" "$1" && return 0
    sleep 0.1
  done
  return 1
}
"$NETCOND" --listen 0 --forward 127.0.0.1:9 --blackout-at 0 --blackout-for 1 --duration 4 --json "$DIR/b.json" >"$DIR/out3" 2>&1 &
PID=$!
PORT=$(listen_port "$DIR/out3") || fail "no listening line: $(cat "$DIR/out3")"
wait_line "$DIR/out3" "blackout starts" || fail "no blackout start: $(cat "$DIR/out3")"
for i in 1 2 3; do echo "dark $i" >"/dev/udp/127.0.0.1/$PORT"; done
wait_line "$DIR/out3" "blackout ends" || fail "no blackout end: $(cat "$DIR/out3")"
for i in 1 2; do echo "light $i" >"/dev/udp/127.0.0.1/$PORT"; done
wait $PID || fail "blackout run exited $?"
grep -q "blackout starts at" "$DIR/out3" || fail "no blackout start line: $(cat "$DIR/out3")"
grep -q "blackout ends at" "$DIR/out3" || fail "no blackout end line: $(cat "$DIR/out3")"
grep -q "to server: in 5 out 2 dropped 0 duplicated 0 reordered 0 blacked out 3 " "$DIR/out3" || fail "blackout counts: $(cat "$DIR/out3")"
jq -e '.blackouts == 1 and .to_server.in == 5 and .to_server.out == 2 and .to_server.blacked_out == 3' "$DIR/b.json" >/dev/null || fail "JSON blackouts: $(cat "$DIR/b.json")"
"$NETCOND" --listen 0 --forward 127.0.0.1:9 >"$DIR/out4" 2>&1 &
PID=$!
PORT=$(listen_port "$DIR/out4") || fail "no listening line"
kill -USR1 $PID
wait_line "$DIR/out4" "blackout starts" || fail "SIGUSR1 started no blackout: $(cat "$DIR/out4")"
echo "dark" >"/dev/udp/127.0.0.1/$PORT"
sleep 0.3
kill -USR2 $PID
wait_line "$DIR/out4" "blackout ends" || fail "SIGUSR2 ended no blackout: $(cat "$DIR/out4")"
echo "light" >"/dev/udp/127.0.0.1/$PORT"
sleep 0.3
kill -TERM $PID
wait $PID || fail "signalled blackout run exited $?"
grep -q "blackout starts at .* (SIGUSR1)" "$DIR/out4" || fail "SIGUSR1 did not start a blackout: $(cat "$DIR/out4")"
grep -q "blackout ends at .* (SIGUSR2)" "$DIR/out4" || fail "SIGUSR2 did not end it: $(cat "$DIR/out4")"
grep -q "to server: in 2 out 1 .* blacked out 1 " "$DIR/out4" || fail "signalled blackout counts: $(cat "$DIR/out4")"
echo "kumite-netcond command line: ok"
