#!/bin/sh
# Each node executable contains only its own node and nothing of the tooling: its own Run*Node,
# not the other two, no symbol of the other two state machines (dcada::simserver, robot, coord),
# no symbol of dcada::cli, sweep, train, wire or runtime, and no libpcap.
# usage: node_executables_test.sh SIM_SERVER ROBOT_AGENT COORDINATOR
set -u
status=0
fail() {
  echo "FAIL: $*"
  status=1
}

check() {
  exe=$1
  own=$2
  machine=$3
  symbols=$(nm -C "$exe") || {
    fail "nm $exe"
    return
  }
  for node in RunSimNode RunRobotNode RunCoordinatorNode; do
    if printf '%s\n' "$symbols" | grep -q " T dcada::dds::$node("; then
      [ "$node" = "$own" ] || fail "$exe contains $node"
    else
      [ "$node" != "$own" ] || fail "$exe lacks its own node $node"
    fi
  done
  for ns in simserver robot coord; do
    if printf '%s\n' "$symbols" | grep -q "dcada::$ns::"; then
      [ "$ns" = "$machine" ] || fail "$exe contains symbols of the machine dcada::$ns"
    else
      [ "$ns" != "$machine" ] || fail "$exe lacks its own machine dcada::$ns"
    fi
  done
  tooling=$(printf '%s\n' "$symbols" | grep -E 'dcada::(cli|sweep|train|wire|runtime)::' | head -n 5)
  [ -z "$tooling" ] || fail "$exe contains tooling symbols, e.g.
$tooling"
  libraries=$(ldd "$exe") || {
    fail "ldd $exe"
    return
  }
  if printf '%s\n' "$libraries" | grep -q libpcap; then fail "$exe links libpcap"; fi
  echo "checked $exe ($own)"
}

check "$1" RunSimNode simserver
check "$2" RunRobotNode robot
check "$3" RunCoordinatorNode coord
exit $status
