#!/bin/sh
# Includes point down the tiers: nothing in the DDS kit, the process folders or the libraries
# below both runtimes (common/policy, common/results) includes the tooling tier (common/cli,
# sweep, train, wire), and the DDS kit includes neither the in-memory runtime nor a machine.
# usage: include_tiers_test.sh SOURCE_DIR
set -u
cd "$1" || exit 1
status=0
tooling=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"common/(cli|sweep|train|wire)/' \
  common/dds common/policy common/results robot_agent sim_server coordinator)
if [ -n "$tooling" ]; then
  echo "FAIL: includes of the tooling tier:"
  echo "$tooling"
  status=1
fi
upward=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"(common/runtime|robot_agent|sim_server|coordinator)/' \
  common/dds)
if [ -n "$upward" ]; then
  echo "FAIL: the DDS kit includes the runtime or a machine:"
  echo "$upward"
  status=1
fi
# the check must have seen the sources it guards
[ -f common/dds/node_main.cc ] && [ -f robot_agent/robot_node.cc ] || {
  echo "FAIL: sources not found under $1"
  status=1
}
[ $status -ne 0 ] || echo "no include crosses the tiers"
exit $status
