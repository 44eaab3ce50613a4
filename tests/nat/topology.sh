# Two homes behind two routers on a pretend internet, built from network namespaces (sourced
# by nat_test.sh). Nothing here touches the machine's own network: every interface is a veth
# created inside the test's own namespaces, the "internet" prefix 11.77.0.0/16 exists only on
# those links, and no namespace has a route to anything else. topo_down removes it all.
#
#   home A 10.1.0.2 --lan-- router A 11.77.1.2 --\
#                                                  internet (11.77.1.1, 11.77.2.1; STUN on 11.77.9.1 and 11.77.9.2)
#   home B 10.2.0.2 --lan-- router B 11.77.2.2 --/
#
# The routers masquerade and firewall their outside like home routers do (nothing comes in
# that was not asked for). NAT kinds:
#   restricted  Linux's masquerade: one public port per socket, answers only from where it sent
#               (port-restricted cone)
#   full        restricted, plus every inbound UDP port forwarded to the home (full cone)
#   symmetric   masquerade fully-random: a new public port for every destination
# The "internet" prefix is not reserved on purpose: miniupnpd refuses to map when the router's
# outside address is private or a documentation range.

topo_prefix=""
topo_names=()
topo_pids=()

topo_ns() { echo "${topo_prefix}$1"; }
in_ns() {
  local ns
  ns=$(topo_ns "$1")
  shift
  ip netns exec "$ns" "$@"
}

# topo_can: true when this process may build namespaces (root, ip netns, nft); else prints why.
topo_can() {
  [[ $(id -u) -eq 0 ]] || { echo "not root"; return 1; }
  command -v ip >/dev/null || { echo "no ip (iproute2)"; return 1; }
  command -v nft >/dev/null || { echo "no nft (nftables)"; return 1; }
  local probe="knprobe$$"
  ip netns add "$probe" 2>/dev/null || { echo "cannot create a network namespace"; return 1; }
  if ! ip netns exec "$probe" ip link add vprobe0 type veth peer name vprobe1 2>/dev/null; then
    ip netns del "$probe"
    echo "cannot create veth links in a namespace"
    return 1
  fi
  if ! ip netns exec "$probe" nft add table inet probe 2>/dev/null; then
    ip netns del "$probe"
    echo "nftables does not work in a namespace"
    return 1
  fi
  ip netns del "$probe"
}

topo_add_ns() {
  local ns
  ns=$(topo_ns "$1")
  ip netns add "$ns"
  topo_names+=("$ns")
  ip netns exec "$ns" ip link set lo up
}

# topo_link NS1 IF1 NS2 IF2: a veth pair between two of our namespaces.
topo_link() {
  ip link add "$2" netns "$(topo_ns "$1")" type veth peer name "$4" netns "$(topo_ns "$3")"
  in_ns "$1" ip link set "$2" up
  in_ns "$3" ip link set "$4" up
}

# topo_router NAME HOME_NET KIND: the nftables of a home router (KIND as above), with the
# table and chains miniupnpd expects (table inet filter; its chains stay empty unless it runs).
topo_router() {
  local name=$1 home=$2 kind=$3 masq="masquerade" full_in="" full_fwd=""
  [[ $kind == symmetric ]] && masq="masquerade fully-random"
  if [[ $kind == full ]]; then
    full_in="iifname \"wan\" udp dport 1024-65535 dnat ip to $home"
    full_fwd="ct status dnat accept"
  fi
  in_ns "$name" sysctl -qw net.ipv4.ip_forward=1
  in_ns "$name" nft -f - <<NFT
table inet filter {
  chain input {
    type filter hook input priority 0; policy drop;
    ct state established,related accept
    iifname "lo" accept
    iifname "lan" accept
    meta l4proto icmp accept
  }
  chain forward {
    type filter hook forward priority 0; policy drop;
    ct state established,related accept
    iifname "lan" accept
    jump miniupnpd
    $full_fwd
  }
  chain miniupnpd {
  }
  chain prerouting {
    type nat hook prerouting priority -100; policy accept;
    jump prerouting_miniupnpd
    $full_in
  }
  chain postrouting {
    type nat hook postrouting priority 100; policy accept;
    jump postrouting_miniupnpd
    oifname "wan" $masq
  }
  chain prerouting_miniupnpd {
  }
  chain postrouting_miniupnpd {
  }
}
NFT
}

# topo_up PREFIX KIND_A KIND_B: builds the two homes, routers and the internet.
topo_up() {
  topo_prefix=$1
  local a=$2 b=$3
  for n in inet ra ha rb hb; do topo_add_ns "$n"; done
  topo_link inet ra ra wan
  topo_link inet rb rb wan
  topo_link ra lan ha lan
  topo_link rb lan hb lan
  in_ns inet sysctl -qw net.ipv4.ip_forward=1
  in_ns inet ip addr add 11.77.1.1/24 dev ra
  in_ns inet ip addr add 11.77.2.1/24 dev rb
  in_ns inet ip addr add 11.77.9.1/32 dev lo  # the STUN server's two addresses (no dummy devices everywhere)
  in_ns inet ip addr add 11.77.9.2/32 dev lo
  in_ns ra ip addr add 11.77.1.2/24 dev wan
  in_ns ra ip route add default via 11.77.1.1
  in_ns ra ip addr add 10.1.0.1/24 dev lan
  in_ns ha ip addr add 10.1.0.2/24 dev lan
  in_ns ha ip route add default via 10.1.0.1
  in_ns rb ip addr add 11.77.2.2/24 dev wan
  in_ns rb ip route add default via 11.77.2.1
  in_ns rb ip addr add 10.2.0.1/24 dev lan
  in_ns hb ip addr add 10.2.0.2/24 dev lan
  in_ns hb ip route add default via 10.2.0.1
  topo_router ra 10.1.0.2 "$a"
  topo_router rb 10.2.0.2 "$b"
}

# topo_spawn NS LOG CMD...: runs CMD in namespace NS in the background; sets topo_spawned.
topo_spawn() {
  local ns=$1 log=$2
  shift 2
  # ip itself, not the in_ns function: $! is then the command's own pid (ip execs it), so a
  # signal sent to it reaches the program, not a subshell.
  ip netns exec "$(topo_ns "$ns")" "$@" >"$log" 2>&1 &
  topo_spawned=$!
  topo_pids+=("$topo_spawned")
}

# topo_stun DIR: coturn as a plain STUN server on 11.77.9.1 and 11.77.9.2, port 3478 (two
# addresses: it then names the second in its answers, RFC 5780, and kumite tests the NAT).
topo_stun() {
  local dir=$1
  # -c /dev/null: not the package's /etc/turnserver.conf, which turns RFC 5780 off.
  topo_spawn inet "$dir/turnserver.log" turnserver -c /dev/null --stun-only --no-cli --no-tls --no-dtls --no-auth \
    --listening-ip 11.77.9.1 --listening-ip 11.77.9.2 --listening-port 3478 --log-file stdout --simple-log \
    --pidfile "$dir/turnserver.pid" --userdb "$dir/turndb" --no-stdout-log
  local i
  for ((i = 0; i < 50; i++)); do
    in_ns inet ss -lun 2>/dev/null | grep -q '11.77.9.2:3478' && return 0
    sleep 0.1
  done
  echo "coturn did not start: $(cat "$dir/turnserver.log")"
  return 1
}

# topo_upnp ROUTER HOME_NET DIR [upnp|natpmp|both]: miniupnpd on a router, in the foreground.
topo_upnp() {
  local router=$1 net=$2 dir=$3 what=${4:-both} upnp=yes pmp=yes
  [[ $what == natpmp ]] && upnp=no
  [[ $what == upnp ]] && pmp=no
  cat >"$dir/miniupnpd-$router.conf" <<CONF
ext_ifname=wan
listening_ip=lan
http_port=0
enable_upnp=$upnp
enable_natpmp=$pmp
secure_mode=yes
system_uptime=yes
notify_interval=60
uuid=3d3cec3a-8cf0-11e0-98ee-00$(printf '%010d' $$)
lease_file=$dir/miniupnpd-$router.leases
allow 1024-65535 $net 1024-65535
deny 0-65535 0.0.0.0/0 0-65535
CONF
  topo_spawn "$router" "$dir/miniupnpd-$router.log" miniupnpd -d -f "$dir/miniupnpd-$router.conf" -P "$dir/miniupnpd-$router.pid"
  local i
  for ((i = 0; i < 50; i++)); do
    in_ns "$router" ss -lun 2>/dev/null | grep -Eq ':(1900|5351) ' && return 0
    sleep 0.1
  done
  echo "miniupnpd did not start: $(cat "$dir/miniupnpd-$router.log")"
  return 1
}

# topo_netem DELAY LOSS: netem delay and loss on both internet links, both directions; false
# (with the reason) when the kernel has no netem.
topo_netem() {
  local dev
  for dev in ra rb; do in_ns inet tc qdisc add dev "$dev" root netem delay "$1" loss "$2" 2>&1 || return 1; done
  in_ns ra tc qdisc add dev wan root netem delay "$1" loss "$2" && in_ns rb tc qdisc add dev wan root netem delay "$1" loss "$2"
}

# topo_queue RATE LATENCY: the kernel's token-bucket queue (tbf) on both internet links, both
# directions: bursts above RATE wait in the queue up to LATENCY (for kernels without netem, so
# the case still runs through real kernel queueing). False when tbf is missing too.
topo_queue() {
  local dev
  for dev in ra rb; do in_ns inet tc qdisc add dev "$dev" root tbf rate "$1" burst 1600 latency "$2" 2>&1 || return 1; done
  in_ns ra tc qdisc add dev wan root tbf rate "$1" burst 1600 latency "$2" &&
    in_ns rb tc qdisc add dev wan root tbf rate "$1" burst 1600 latency "$2"
}

# topo_queue_figures: "sent N pkt, overlimits N, dropped N" summed over the queues topo_queue made.
topo_queue_figures() {
  { in_ns inet tc -s qdisc show; in_ns ra tc -s qdisc show dev wan; in_ns rb tc -s qdisc show dev wan; } 2>/dev/null |
    awk '/^qdisc tbf/ {q = 1} q && /Sent/ {gsub(/[(),]/, " "); for (i = 1; i <= NF; i++) {
           if ($i == "pkt") p += $(i - 1); if ($i == "dropped") d += $(i + 1); if ($i == "overlimits") o += $(i + 1) } q = 0 }
         END {printf "sent %d pkt, overlimits %d, dropped %d\n", p, o, d}'
}

# topo_loss PERCENT: the internet namespace drops PERCENT % of what it forwards, at random
# (nftables; for kernels without netem).
topo_loss() {
  in_ns inet nft add table inet loss
  in_ns inet nft add chain inet loss forward '{ type filter hook forward priority 0; }'
  in_ns inet nft add rule inet loss forward numgen random mod 100 lt "$1" counter drop
}

# topo_no_ipv6 NS...: no IPv6 in these namespaces (its router solicitations would be traffic
# of the kernel's own beside the programs under test).
topo_no_ipv6() {
  local n
  for n in "$@"; do
    in_ns "$n" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
    in_ns "$n" sysctl -qw net.ipv6.conf.default.disable_ipv6=1
  done
}

topo_down() {
  local p
  for p in "${topo_pids[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.2
  for p in "${topo_pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  local ns
  for ns in "${topo_names[@]}"; do ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null; done
  for ns in "${topo_names[@]}"; do ip netns del "$ns" 2>/dev/null; done
  topo_names=()
  topo_pids=()
}
