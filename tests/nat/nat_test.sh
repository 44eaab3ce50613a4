#!/usr/bin/env bash
# Hosting from a home network, tested through real NATs: real `kumite host` / `kumite join`
# processes in network namespaces this script builds (topology.sh) and removes on every path.
# Nothing leaves the machine: every address used exists only inside these namespaces.
# Where namespaces cannot be built the case says why and exits 77 (CTest: skipped).
# Usage: nat_test.sh CASE KUMITE DATA_DIR
#   CASE: offline upnp natpmp punch-restricted punch-full punch-netem punch-loss symmetric lan
set -u
case_name=$1 kumite=$2 data=$3
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=topology.sh
source "$here/topology.sh"
scratch=$(mktemp -d)
prefix="kn$$"
cleanup() {
  topo_down
  rm -rf "/etc/netns/${prefix}w" "$scratch"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
if ! why=$(topo_can); then
  echo "SKIP: cannot build network namespaces here ($why)"
  exit 77
fi
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
bots=(--headless --ai 1 --generations 1 --threads 1 --data "$data")
final='^frame=[0-9]+ hash=[0-9a-f]{16} score=-?[0-9]+:-?[0-9]+$'
discover=(env -u KUMITE_NO_DISCOVERY)  # the router and STUN work is on by default; the suite turns it off
stun=(--stun 11.77.9.1)

# wait_for FILE REGEX [SECONDS]: waits until FILE holds a line matching REGEX; prints the match.
wait_for() {
  local file=$1 regex=$2 seconds=${3:-20} i
  for ((i = 0; i < seconds * 10; i++)); do
    if grep -Eo -- "$regex" "$file" 2>/dev/null | head -n1 | grep .; then return 0; fi
    sleep 0.1
  done
  return 1
}

# run NS NAME SECONDS CMD...: CMD in namespace NS in the background, bounded by `timeout`;
# output in NAME.out/.err; sets pid.
run() {
  local ns=$1 name=$2 seconds=$3
  shift 3
  # ip execs timeout, so $! is timeout's pid and a signal sent to it is passed on to CMD.
  ip netns exec "$(topo_ns "$ns")" timeout -k 5 "$seconds" "$@" >"$scratch/$name.out" 2>"$scratch/$name.err" &
  pid=$!
  topo_pids+=("$pid")
}

# finish PID NAME: waits; fails the case unless the run ended in agreement (exit 0 and the final line).
finish() {
  wait "$1"
  local rc=$?
  [[ $rc -eq 0 ]] || fail "$2 exited $rc: $(tail -n 5 "$scratch/$2.err")"
  grep -Eq "$final" "$scratch/$2.out" || fail "$2 printed no final line"
}

show() { sed "s/^/  $1: /" "$scratch/$1.err"; }

# The host's state of the router's UPnP table: the DNAT rules miniupnpd added.
mapped_rules() { in_ns ra nft list chain inet filter prerouting_miniupnpd 2>/dev/null | grep -c dnat; }

case_offline() {
  # A host started the way the test suite starts it (KUMITE_NO_DISCOVERY set once in CTest)
  # sends nothing to any address but loopback, even where a default route exists: the
  # namespace's only outside link leads to a sink, and nft counts what leaves by it.
  [[ ${KUMITE_NO_DISCOVERY:-} == 1 ]] || fail "the suite does not set KUMITE_NO_DISCOVERY=1 for its tests"
  topo_prefix=$prefix
  topo_add_ns w
  topo_add_ns s
  topo_no_ipv6 w s
  topo_link w eth0 s eth0
  in_ns w ip addr add 10.99.0.2/24 dev eth0
  in_ns w ip route add default via 10.99.0.1
  in_ns s ip addr add 10.99.0.1/24 dev eth0
  in_ns s nft add table inet sink
  in_ns s nft add chain inet sink in '{ type filter hook input priority 0; policy drop; }'
  # Name lookups (a STUN server's name) would go to the sink too.
  mkdir -p "/etc/netns/${prefix}w"
  echo "nameserver 10.99.0.1" >"/etc/netns/${prefix}w/resolv.conf"
  in_ns w nft add table inet watch
  in_ns w nft add chain inet watch out '{ type filter hook output priority 0; }'
  in_ns w nft add rule inet watch out oifname != "lo" counter drop
  count() { in_ns w nft list chain inet watch out | grep -Eo 'packets [0-9]+' | grep -Eo '[0-9]+'; }
  local bind
  for bind in 127.0.0.1 0.0.0.0; do
    run w "host-$bind" 60 "$kumite" host "${bots[@]}" --port 0 --bind "$bind" --frames 30
    local hp=$pid port
    port=$(wait_for "$scratch/host-$bind.err" 'UDP port [0-9]+' | grep -Eo '[0-9]+$')
    [[ -n $port ]] || { fail "host ($bind) said no port: $(cat "$scratch/host-$bind.err")"; continue; }
    run w "join-$bind" 60 "$kumite" join "127.0.0.1:$port" "${bots[@]}" --frames 30
    finish "$pid" "join-$bind"
    finish "$hp" "host-$bind"
  done
  local sent
  sent=$(count)
  [[ $sent == 0 ]] || { fail "hosts started as the suite starts them sent $sent packets off loopback"; in_ns w nft list ruleset; }
  # The control: the same host without the suite's setting does try the router and STUN, and
  # the counter sees it (so a zero above means something).
  run w control 30 "${discover[@]}" "$kumite" host "${bots[@]}" --port 0 --frames 30
  local cp=$pid
  wait_for "$scratch/control.err" 'port mapping: .*(UPnP|NAT-PMP)' 15 >/dev/null || fail "the control host never tried port mapping"
  kill -TERM "$cp" 2>/dev/null
  wait "$cp"
  sent=$(count)
  [[ $sent -gt 0 ]] || fail "the control host (discovery on) sent nothing the counter saw: the check cannot fail"
  echo "offline: suite-started hosts sent 0 packets off loopback; the control sent $sent"
}

case_upnp() {
  topo_up "$prefix" restricted restricted
  topo_stun "$scratch" || { fail "no STUN server"; return; }
  topo_upnp ra 10.1.0.0/24 "$scratch" upnp || { fail "no miniupnpd"; return; }
  run ha host 90 "${discover[@]}" "$kumite" host "${bots[@]}" "${stun[@]}" --frames 60
  local hp=$pid address
  address=$(wait_for "$scratch/host.err" 'tell your friend:  kumite join [0-9.]+:[0-9]+' 20 | grep -Eo '[0-9.]+:[0-9]+$')
  [[ $address == 11.77.1.2:7777 ]] || { fail "the host did not tell its mapped public address (got '$address')"; show host; return; }
  grep -q 'UPnP: the router forwards UDP 11.77.1.2:7777 to 10.1.0.2:7777' "$scratch/host.err" || fail "no UPnP line"
  [[ $(mapped_rules) -ge 1 ]] || fail "miniupnpd has no rule for the mapping"
  run hb join 90 "$kumite" join "$address" "${bots[@]}" --frames 60
  finish "$pid" join
  finish "$hp" host
  grep -q 'UPnP: removed the forwarding of UDP 7777' "$scratch/host.err" || fail "the host did not say it removed the mapping"
  [[ $(mapped_rules) -eq 0 ]] || fail "the mapping is still on the router after the host exited"
  # A host ended by a signal while it waits removes its mapping too.
  run ha host2 60 "${discover[@]}" "$kumite" host "${bots[@]}" --stun none
  local hp2=$pid
  wait_for "$scratch/host2.err" 'UPnP: the router forwards' 20 >/dev/null || fail "the second host did not map"
  [[ $(mapped_rules) -ge 1 ]] || fail "no rule for the second host's mapping"
  kill -TERM "$hp2"  # timeout passes it on to kumite
  wait "$hp2"
  [[ $(mapped_rules) -eq 0 ]] || { fail "SIGTERM left the mapping on the router"; show host2; }
  grep -q 'UPnP: removed' "$scratch/host2.err" || fail "the signalled host did not say it removed the mapping"
  echo "upnp: joined by the mapped address $address; the mapping was removed after the match and after SIGTERM"
}

case_natpmp() {
  topo_up "$prefix" restricted restricted
  topo_upnp ra 10.1.0.0/24 "$scratch" natpmp || { fail "no miniupnpd"; return; }
  run ha host 90 "${discover[@]}" "$kumite" host "${bots[@]}" --stun none --frames 60
  local hp=$pid address
  address=$(wait_for "$scratch/host.err" 'tell your friend:  kumite join [0-9.]+:[0-9]+' 20 | grep -Eo '[0-9.]+:[0-9]+$')
  [[ $address == 11.77.1.2:7777 ]] || { fail "no NAT-PMP mapped address (got '$address')"; show host; return; }
  grep -q 'NAT-PMP: gateway 10.1.0.1 forwards UDP 11.77.1.2:7777' "$scratch/host.err" || fail "no NAT-PMP line"
  run hb join 90 "$kumite" join "$address" "${bots[@]}" --frames 60
  finish "$pid" join
  finish "$hp" host
  grep -q 'NAT-PMP: removed the forwarding of UDP 7777' "$scratch/host.err" || fail "the host did not remove its NAT-PMP mapping"
  [[ $(mapped_rules) -eq 0 ]] || fail "the NAT-PMP mapping is still on the router"
  echo "natpmp: joined by the mapped address $address; mapping removed"
}

# punch KIND_A KIND_B [netem DELAY LOSS | loss PERCENT]: the match-code exchange of the
# README: the host prints its code, the joiner runs `join CODE --code-out` and sends its own
# code back, the host restarts with --peer; both punch and play.
punch() {
  topo_up "$prefix" "$1" "$2"
  local queued=""
  if [[ ${3:-} == netem ]] && ! why=$(topo_netem "$4" "$5"); then
    # No netem in this kernel: the same path through the kernel's own token-bucket queue (a
    # rate below a match's bursts, so datagrams wait) and nftables loss instead.
    echo "this kernel has no netem ($why): a tbf queue (48 kbit/s, up to 60 ms) and ${5%\%} % nftables loss instead"
    why=$(topo_queue 48kbit 60ms) || { echo "SKIP: no netem and no tbf qdisc either ($why)"; exit 77; }
    topo_loss "${5%\%}"
    queued=1
  fi
  [[ ${3:-} == loss ]] && topo_loss "$4"
  topo_stun "$scratch" || { fail "no STUN server"; return; }
  run ha host1 40 "${discover[@]}" "$kumite" host "${bots[@]}" "${stun[@]}"
  local hcode
  hcode=$(wait_for "$scratch/host1.err" 'kumite join [0-9A-Z-]{14} --code-out' 20 | grep -Eo '[0-9A-Z]{4}-[0-9A-Z]{4}-[0-9A-Z]{4}')
  [[ -n $hcode ]] || { fail "the host printed no code to send"; show host1; return; }
  kill -TERM "$pid"
  wait "$pid"
  run hb join 90 "$kumite" join "$hcode" --code-out "${stun[@]}" "${bots[@]}" --frames 60
  local jp=$pid jcode
  jcode=$(wait_for "$scratch/join.err" 'your match code: [0-9A-Z-]{14}' 20 | grep -Eo '[0-9A-Z]{4}-[0-9A-Z]{4}-[0-9A-Z]{4}')
  [[ -n $jcode ]] || { fail "the joiner printed no code"; show join; return; }
  run ha host 90 "$kumite" host "${bots[@]}" --peer "$jcode" "${stun[@]}" --frames 60
  local hp=$pid
  finish "$jp" join
  finish "$hp" host
  grep -Eq 'hole punching: path open from local UDP port [0-9]+ to the host at 11.77.1.2:7777, round trip [0-9.]+ ms' \
    "$scratch/join.err" || { fail "the joiner did not show the path and round trip"; show join; }
  grep -Eq 'hole punching: (path open|the joiner got through from 11.77.2.2)' "$scratch/host.err" ||
    { fail "the host did not show the path"; show host; }
  if [[ -n $queued ]]; then
    local figures
    figures=$(topo_queue_figures)
    echo "kernel queues: $figures"
    [[ $figures =~ overlimits\ ([0-9]+) && ${BASH_REMATCH[1]} -gt 0 ]] ||
      fail "no datagram ever waited in the kernel's queue ($figures)"
  fi
  echo "punch $1/$2${3:+ $3 ${*:4}}: codes $hcode / $jcode; $(grep -Eo 'path open.*' "$scratch/join.err" | head -n1)"
}

case_symmetric() {
  topo_up "$prefix" symmetric symmetric
  topo_stun "$scratch" || { fail "no STUN server"; return; }
  run ha host1 40 "${discover[@]}" "$kumite" host "${bots[@]}" "${stun[@]}" --no-port-mapping
  local hcode
  hcode=$(wait_for "$scratch/host1.err" 'kumite join [0-9A-Z-]{14} --code-out' 20 | grep -Eo '[0-9A-Z]{4}-[0-9A-Z]{4}-[0-9A-Z]{4}')
  [[ -n $hcode ]] || { fail "the host printed no code"; show host1; return; }
  grep -q 'symmetric' "$scratch/host1.err" || fail "the host's STUN test did not find its NAT symmetric"
  kill -TERM "$pid"
  wait "$pid"
  local start=$SECONDS
  run hb join 60 "$kumite" join "$hcode" --code-out "${stun[@]}" "${bots[@]}" --frames 60
  wait "$pid"
  local rc=$? took=$((SECONDS - start))
  [[ $rc -eq 5 ]] || fail "the joiner exited $rc, not 5 (no connection)"
  [[ $took -le 15 ]] || fail "the joiner took $took s to give up"
  grep -q 'both NATs give every destination its own port' "$scratch/join.err" || { fail "no plain message about symmetric NATs"; show join; }
  grep -q 'What will work' "$scratch/join.err" || fail "the message does not say what will work"
  echo "symmetric: the joiner gave up in $took s: $(grep -Eo 'both NATs.*' "$scratch/join.err" | head -c 160)"
}

case_lan() {
  # Discovery finds nothing here and takes its full timeouts (no UPnP router, STUN at a silent
  # address). A joiner on the same network must not wait for any of it: it knocks before the
  # host starts, and the host's log must show the match started before even UPnP discovery
  # (the first step, 2 s) gave up: an order, which a loaded machine cannot fake or break.
  topo_up "$prefix" restricted restricted
  run ra join 60 "$kumite" join 10.1.0.2:7777 "${bots[@]}" --frames 30
  local jp=$pid
  sleep 1
  run ha host 60 "${discover[@]}" "$kumite" host "${bots[@]}" --stun 11.77.9.9 --frames 30
  local hp=$pid
  wait_for "$scratch/join.err" 'match started' 30 >/dev/null || fail "the LAN match did not start"
  finish "$jp" join
  finish "$hp" host
  local started gave_up
  started=$(grep -n 'match started' "$scratch/host.err" | head -n1 | cut -d: -f1)
  gave_up=$(grep -n 'port mapping: UPnP: no router answered' "$scratch/host.err" | head -n1 | cut -d: -f1)
  [[ -n $gave_up ]] || fail "the host did not try UPnP"
  [[ -n $started && -n $gave_up && $started -lt $gave_up ]] || { fail "the match did not start before discovery gave up"; show host; }
  echo "lan: the match started (host log line $started) before UPnP discovery gave up (line $gave_up)"
}

case "$case_name" in
  offline) case_offline ;;
  upnp) case_upnp ;;
  natpmp) case_natpmp ;;
  punch-restricted) punch restricted restricted ;;
  punch-full) punch full restricted ;;
  punch-netem) punch restricted restricted netem 30ms 3% ;;
  punch-loss) punch restricted restricted loss 5 ;;
  symmetric) case_symmetric ;;
  lan) case_lan ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
[[ $failures -eq 0 ]] || exit 1
echo "PASS: $case_name"
