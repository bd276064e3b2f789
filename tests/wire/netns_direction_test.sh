#!/usr/bin/env bash
# Two hosts joined by a veth pair (network namespaces dcap-a and dcap-b, MTU 1500): each
# captures what it sends (direction out, dcada_wire_capture), and `dcada wire --pcap A --pcap B`
# counts every datagram exactly once, fragmented ones reassembled, a multicast datagram once per
# send; captures of both directions count each datagram twice; a datagram from a port of the
# domain's range to a foreign port is not captured. Needs root (exit 77: skipped).
# Usage: netns_direction_test.sh DCADA_WIRE_CAPTURE DCADA
set -euo pipefail
capture_tool=$1
dcada=$2
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then
  echo "skipped: needs root and iproute2 (network namespaces)"
  exit 77
fi
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  ip netns del dcap-a 2> /dev/null || true
  ip netns del dcap-b 2> /dev/null || true
  ip link del dcap-va 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
cleanup_ns_only() { ip netns del dcap-a 2> /dev/null || true; ip netns del dcap-b 2> /dev/null || true; }
cleanup_ns_only
ip netns add dcap-a
ip netns add dcap-b
ip link add dcap-va mtu 1500 type veth peer name dcap-vb mtu 1500
ip link set dcap-va netns dcap-a
ip link set dcap-vb netns dcap-b
ip -n dcap-a addr add 10.231.0.1/24 dev dcap-va
ip -n dcap-b addr add 10.231.0.2/24 dev dcap-vb
for ns in dcap-a dcap-b; do
  ip -n $ns link set lo up
  ip -n $ns link set "dcap-v${ns#dcap-}" up
  ip -n $ns route add 224.0.0.0/4 dev "dcap-v${ns#dcap-}"
done

domain=0  # ports 7400-7649; the namespaces are this test's own
start() {  # NS IFACE DIRECTION FILE
  ip netns exec "$1" "$capture_tool" $domain "$4" "$2" "$3" 2> "$4.log" &
  pids+=($!)
}
start dcap-a dcap-va out "$work/a_out.pcap"
start dcap-b dcap-vb out "$work/b_out.pcap"
start dcap-a dcap-va inout "$work/a_inout.pcap"
start dcap-b dcap-vb inout "$work/b_inout.pcap"
sleep 1
# a sink in b and in a so that nothing answers with ICMP port unreachable
send() {  # NS SRC_PORT DST DST_PORT SIZE COUNT
  ip netns exec "$1" python3 - "$2" "$3" "$4" "$5" "$6" << 'PY'
import socket, sys
src, dst, dport, size, count = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
s.bind(("", src))
# an RTPS header (20 bytes) and padding: a valid RTPS message without submessages
payload = b"RTPS\x02\x01\x01\x10" + bytes(12) + bytes(max(0, size - 20))
for _ in range(count):
    s.sendto(payload, (dst, dport))
PY
}
send dcap-a 7420 10.231.0.2 7410 200 5     # small, a -> b
send dcap-a 7421 10.231.0.2 7410 3000 4    # 3000 bytes: 3 fragments each at MTU 1500
send dcap-b 7422 10.231.0.1 7411 500 3     # b -> a
send dcap-a 7423 10.231.0.2 9999 100 2     # from the domain's range to a foreign port: not ours
send dcap-a 7424 239.255.0.1 7400 1600 1   # multicast, 2 fragments, one send
sleep 1
for p in "${pids[@]}"; do kill -TERM "$p"; done
for p in "${pids[@]}"; do wait "$p"; done
pids=()

count() {  # FILE... -> datagrams reassembled_datagrams ip_fragments of the merge
  local dir=$work/run_$RANDOM
  mkdir -p "$dir"
  local args=()
  for f in "$@"; do args+=(--pcap "$f"); done
  "$dcada" wire "$dir" "${args[@]}" > /dev/null 2> "$dir/err" || true
  python3 -c 'import json,sys; c=json.load(open(sys.argv[1]))["capture"]; print(c["datagrams"], c["reassembled_datagrams"], c["ip_fragments"], c["ps_drop"])' "$dir/wire.json"
}
fail=0
check() {  # WHAT GOT EXPECTED
  if [ "$2" = "$3" ]; then echo "ok: $1: $2"; else echo "FAIL: $1: got '$2', expected '$3'"; fail=1; fi
}
# datagrams, reassembled, fragments, kernel drops
check "a's outgoing capture" "$(count "$work/a_out.pcap")" "10 5 14 0"
check "b's outgoing capture" "$(count "$work/b_out.pcap")" "3 0 0 0"
check "merge of the outgoing captures: every datagram once" \
  "$(count "$work/a_out.pcap" "$work/b_out.pcap")" "13 5 14 0"
check "merge of captures of both directions: twice" \
  "$(count "$work/a_inout.pcap" "$work/b_inout.pcap")" "26 10 28 0"
exit $fail
