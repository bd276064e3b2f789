#!/usr/bin/env bash
# A multi-host testbed on one machine (docs/DISTRIBUTED.md §Across hosts): network namespaces
# joined by veth pairs with a 1500-byte MTU, the same experiment split across them with a launch
# plan (simulator and coordinator on host "a", the robots on host "b" or on one host each), and
# its episodes.jsonl compared with the same experiment on loopback. Removes every namespace and
# link it created, also on failure or Ctrl-C. Needs root (ip netns); exits 77 without it.
#
# Usage: deploy/netns_testbed.sh [options] [-- extra dcada launch flags]
#   --layout two|five   two namespaces (a: sim + coordinator, b: four robots; one veth pair) or
#                       five (a, and one per robot, joined by a bridge in a); default two
#   --multicast on|off  Cyclone multicast discovery and data (off: unicast peers); default on
#   --budget N          joint steps (default 3000)
#   --method M          default dcada; --env, --level, --seed likewise (mapping H3, seed 3)
#   --security off|sign|encrypt   default sign (one security directory copied to every host)
#   --capture           capture what each host sends (its veth or bridge, and lo) and analyse
#                       the merged captures with dcada wire on host a's run directory
#   --out DIR           work directory, kept (default: a new one under /tmp, removed after a
#                       run that passed)
#   --no-loopback       skip the loopback run (compare with nothing)
# Exit status: 0 when the split run's episodes.jsonl equals the loopback run's; 1 when not or a
# run failed; 2 on a usage error; 77 when this machine cannot make network namespaces.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DCADA_BUILD_DIR:-$here/build}
dcada=$build/dcada

layout=two multicast=on budget=3000 method=dcada env=mapping level=H3 seed=3 security=sign
capture=0 out="" loopback=1 extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --layout) layout=$2; shift ;;
    --multicast) multicast=$2; shift ;;
    --budget) budget=$2; shift ;;
    --method) method=$2; shift ;;
    --env) env=$2; shift ;;
    --level) level=$2; shift ;;
    --seed) seed=$2; shift ;;
    --security) security=$2; shift ;;
    --capture) capture=1 ;;
    --out) out=$2; shift ;;
    --no-loopback) loopback=0 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "netns_testbed: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case "$layout" in two|five) ;; *) echo "netns_testbed: --layout two or five" >&2; exit 2 ;; esac
case "$multicast" in on|off) ;; *) echo "netns_testbed: --multicast on or off" >&2; exit 2 ;; esac

if [ "$(id -u)" -ne 0 ]; then
  echo "netns_testbed: skipped: needs root to create network namespaces (ip netns add)" >&2
  exit 77
fi
if ! command -v ip >/dev/null || ! ip netns list >/dev/null 2>&1; then
  echo "netns_testbed: skipped: 'ip netns' is not available on this machine" >&2
  exit 77
fi
[ -x "$dcada" ] || { echo "netns_testbed: $dcada not built (cmake --build build)" >&2; exit 1; }

tag="dtb$$"  # every namespace and link of this testbed starts with it
namespaces=()
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  # deleting a namespace deletes the links in it (and their peers)
  for ns in "${namespaces[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  local left
  left=$(ip netns list | grep -c "^$tag" || true)
  [ "$left" = 0 ] || echo "netns_testbed: warning: $left namespaces named $tag* remain" >&2
  if [ "$rc" = 0 ] && [ "${temp_out:-0}" = 1 ]; then rm -rf "$out"; fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

mkns() {
  ip netns add "$1"
  namespaces+=("$1")
  ip -n "$1" link set lo up
}

temp_out=0
if [ -z "$out" ]; then out=$(mktemp -d /tmp/dcada-netns.XXXXXX); temp_out=1; fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
mtu=1500
subnet=10.231.7
# hosts: name, namespace, interface, address
declare -a host_names host_ns host_if host_addr
mkns "$tag-a"
if [ "$layout" = two ]; then
  mkns "$tag-b"
  ip link add "$tag-va" netns "$tag-a" type veth peer name "$tag-vb" netns "$tag-b"
  ip -n "$tag-a" link set "$tag-va" mtu $mtu up
  ip -n "$tag-b" link set "$tag-vb" mtu $mtu up
  ip -n "$tag-a" addr add "$subnet.1/24" dev "$tag-va"
  ip -n "$tag-b" addr add "$subnet.2/24" dev "$tag-vb"
  host_names=(a b); host_ns=("$tag-a" "$tag-b"); host_if=("$tag-va" "$tag-vb")
  host_addr=("$subnet.1" "$subnet.2")
else
  ip -n "$tag-a" link add "$tag-br" type bridge
  # no IGMP snooping: without a querier it could hold back the multicast it has not seen joined
  ip -n "$tag-a" link set "$tag-br" type bridge mcast_snooping 0
  ip -n "$tag-a" link set "$tag-br" mtu $mtu up
  ip -n "$tag-a" addr add "$subnet.1/24" dev "$tag-br"
  host_names=(a); host_ns=("$tag-a"); host_if=("$tag-br"); host_addr=("$subnet.1")
  for r in 0 1 2 3; do
    ns="$tag-r$r"
    mkns "$ns"
    ip link add "$tag-p$r" netns "$tag-a" type veth peer name "$tag-v$r" netns "$ns"
    ip -n "$tag-a" link set "$tag-p$r" mtu $mtu master "$tag-br" up
    ip -n "$ns" link set "$tag-v$r" mtu $mtu up
    ip -n "$ns" addr add "$subnet.$((r + 2))/24" dev "$tag-v$r"
    host_names+=("r$r"); host_ns+=("$ns"); host_if+=("$tag-v$r"); host_addr+=("$subnet.$((r + 2))")
  done
fi

# the experiment every host reads (each host has its own copy in a real deployment)
exp="$out/experiment.pbtxt"
cat > "$exp" <<EOF
env: "$env"
level: "$level"
seed: $seed
budget: $budget
method { name: "$method" }
EOF
domain=$((7 + $$ % 90))
plan="$out/plan.pbtxt"
{
  echo "# written by deploy/netns_testbed.sh: layout $layout, multicast $multicast, MTU $mtu"
  echo "experiment: \"$exp\""
  echo "domain: $domain"
  echo "transport: \"udp\""
  echo "multicast: \"$multicast\""
  if [ "$multicast" = off ]; then
    for a in "${host_addr[@]}"; do echo "peer: \"$a\""; done
  fi
  for i in "${!host_names[@]}"; do
    echo "host {"
    echo "  name: \"${host_names[$i]}\""
    if [ "${host_names[$i]}" = a ]; then
      echo "  role: \"sim_server\""
      echo "  role: \"coordinator\""
    fi
    if [ "$layout" = two ] && [ "${host_names[$i]}" = b ]; then
      for r in 0 1 2 3; do echo "  role: \"robot$r\""; done
    elif [ "$layout" = five ] && [ "${host_names[$i]}" != a ]; then
      echo "  role: \"robot${host_names[$i]#r}\""
    fi
    echo "  interface: \"${host_if[$i]}\""
    if [ "$capture" = 1 ]; then
      echo "  capture: \"${host_if[$i]}\""
      echo "  capture: \"lo\""
    fi
    echo "}"
  done
} > "$plan"

sec_args=(--security "$security")
if [ "$security" != off ]; then
  "$dcada" security init "$out/security" --domain "$domain" --protection "$security" > /dev/null
  sec_args+=(--security-dir "$out/security")
fi
cap_args=()
[ "$capture" = 1 ] && cap_args=(--capture)  # with --plan: the host's capture interfaces

echo "netns_testbed: layout $layout, MTU $mtu, multicast $multicast, domain $domain: ${host_names[*]}" \
  "in ${namespaces[*]}; plan $plan"
start=$SECONDS
for i in "${!host_names[@]}"; do
  ip netns exec "${host_ns[$i]}" "$dcada" launch --plan "$plan" --host "${host_names[$i]}" \
    --out "$out/host-${host_names[$i]}" --overwrite "${sec_args[@]}" "${cap_args[@]}" \
    "${extra[@]}" > "$out/launch-${host_names[$i]}.log" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!pids[@]}"; do
  if ! wait "${pids[$i]}"; then
    echo "netns_testbed: host ${host_names[$i]} failed; its log: $out/launch-${host_names[$i]}.log" >&2
    tail -5 "$out/launch-${host_names[$i]}.log" >&2
    failed=1
  fi
done
pids=()
echo "netns_testbed: split run took $((SECONDS - start)) s"
[ "$failed" = 0 ] || exit 1

split="$out/host-a/episodes.jsonl"
if [ "$capture" = 1 ]; then
  # every host captured what it sent: merged, each datagram counts once
  others=()
  for n in "${host_names[@]}"; do
    [ "$n" = a ] || others+=(--host-dir "$out/host-$n")
  done
  "$dcada" wire "$out/host-a" "${others[@]}" > "$out/wire-team.txt"
  echo "netns_testbed: wire analysis in $out/host-a/wire.json (team channel: $(cat "$out/wire-team.txt"))"
fi
if [ "$loopback" = 1 ]; then
  "$dcada" launch --config "$exp" --out "$out/loopback" --overwrite > "$out/launch-loopback.log" 2>&1 \
    || { echo "netns_testbed: the loopback run failed: $out/launch-loopback.log" >&2; exit 1; }
  if cmp -s "$split" "$out/loopback/episodes.jsonl"; then
    echo "netns_testbed: identical episodes.jsonl ($(wc -l < "$split") episodes) across" \
      "${#host_names[@]} namespaces and on loopback"
  else
    echo "netns_testbed: episodes.jsonl differs between the split run and loopback" >&2
    exit 1
  fi
fi
