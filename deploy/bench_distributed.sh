#!/usr/bin/env bash
# Distributed vs in-process throughput of the same config, in one command (docs/PERFORMANCE.md):
#   deploy/bench_distributed.sh [BUDGET] [extra dcada flags...]
# Runs `dcada run` and `dcada launch` (six processes over Cyclone DDS on loopback) on mapping H3
# DC-Ada, checks that their episodes.jsonl are identical, and prints joint steps/s of both, the
# ratio, and each process's CPU time and peak resident memory. The launch runs without DDS
# Security unless DCADA_BENCH_SECURITY=sign|encrypt (docs/SECURITY.md §Costs has those).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="${DCADA_BUILD_DIR:-$here/build}"
budget="${1:-50000}"
shift || true
out=$(mktemp -d "${TMPDIR:-/tmp}/dcada-bench-XXXXXX")
trap 'rm -rf "$out"' EXIT
flags=(--env mapping --level H3 --method dcada --seed 0 --budget "$budget" "$@")
"$bin/dcada" run "${flags[@]}" --out "$out/inprocess" --overwrite --log-level warn > /dev/null
"$bin/dcada" launch "${flags[@]}" --security "${DCADA_BENCH_SECURITY:-off}" \
  --out "$out/distributed" --overwrite --log-level warn > /dev/null
if cmp -s "$out/inprocess/episodes.jsonl" "$out/distributed/episodes.jsonl"; then
  same=yes
else
  same=NO
fi
/usr/bin/python3 - "$out" "$same" <<'PY'
import json, sys
out, same = sys.argv[1], sys.argv[2]
a = json.load(open(out + "/inprocess/summary.json"))
b = json.load(open(out + "/distributed/summary.json"))
procs = json.load(open(out + "/distributed/processes.json"))["processes"]
print("| runtime | steps | wall s | joint steps/s |")
print("|---|---:|---:|---:|")
print("| in-process | %d | %.2f | %.0f |" % (a["steps_used"], a["wall_seconds"], a["steps_per_second"]))
print("| distributed (6 processes, DDS loopback) | %d | %.2f | %.0f |" % (b["steps_used"], b["wall_seconds"], b["steps_per_second"]))
print()
print("distributed / in-process: %.3f; identical episodes.jsonl: %s" % (b["steps_per_second"] / a["steps_per_second"], same))
print()
print("| process | user CPU s | system CPU s | peak RSS MiB |")
print("|---|---:|---:|---:|")
for p in procs:
    print("| %s | %.2f | %.2f | %.1f |" % (p["name"], p["user_cpu_s"], p["system_cpu_s"], p["max_rss_mib"]))
wakeups = ["%s %.2f" % (p["name"], p["proc"]["counters"]["wakeups"] / max(b["steps_used"], 1))
           for p in procs if "wakeups" in p.get("proc", {}).get("counters", {})]
if wakeups:
    print()
    print("wake-ups of each node's thread (from its waitset) per joint step: " + ", ".join(wakeups))
sim = [p for p in procs if p["name"] == "sim_server"][0].get("proc", {}).get("counters", {})
if sim:
    print()
    print("step round trip (simulator: observations out -> last action in): p50 %.0f us, p99 %.0f us" % (sim["step_rtt_p50_us"], sim["step_rtt_p99_us"]))
PY
[ "$same" = yes ]
