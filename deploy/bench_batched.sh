#!/usr/bin/env bash
# Batched against one-rollout-at-a-time, in process and distributed, per method
# (docs/PERFORMANCE.md §Batched rollouts):
#   deploy/bench_batched.sh [BUDGET] [METHOD...]      (default 200000; all five methods)
# For each method runs `dcada run` and `dcada launch` with --max-batch 1 and 16 on mapping H3,
# seed 0, checks that the four episodes.jsonl are identical, and prints one Markdown table:
# joint steps/s, round trips (the distributed simulator's steps) per joint step and, when this machine can
# capture on lo (root or CAP_NET_RAW; DCADA_BENCH_CAPTURE=0 turns it off), RTPS bytes on the
# wire per joint step (world channel and all channels, from `dcada wire`).
# The launches run without DDS Security unless DCADA_BENCH_SECURITY=sign|encrypt.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="${DCADA_BUILD_DIR:-$here/build}"
budget="${1:-200000}"
shift || true
methods=("$@")
[ ${#methods[@]} -eq 0 ] && methods=(dcada shared random_perturb obs_norm local_ft)
capture=()
[ "${DCADA_BENCH_CAPTURE:-1}" = 1 ] && capture=(--capture)
out=$(mktemp -d "${TMPDIR:-/tmp}/dcada-bench-batched-XXXXXX")
trap 'rm -rf "$out"' EXIT
cd "$here"
for m in "${methods[@]}"; do
  for b in 1 16; do
    flags=(--env mapping --level H3 --method "$m" --seed 0 --budget "$budget" --max-batch "$b"
      --log-level warn)
    "$bin/dcada" run "${flags[@]}" --out "$out/$m/run-$b" --overwrite > /dev/null
    "$bin/dcada" launch "${flags[@]}" "${capture[@]}" --security "${DCADA_BENCH_SECURITY:-off}" \
      --out "$out/$m/launch-$b" --overwrite > /dev/null
    # the capture is large; keep only its analysis
    rm -f "$out/$m/launch-$b/capture.pcap"
  done
  for d in run-16 launch-1 launch-16; do
    cmp -s "$out/$m/run-1/episodes.jsonl" "$out/$m/$d/episodes.jsonl" ||
      { echo "bench_batched: $m $d: episodes.jsonl differs from run-1" >&2; exit 1; }
  done
done
/usr/bin/python3 - "$out" "${methods[@]}" <<'PY'
import json, os, sys
out, methods = sys.argv[1], sys.argv[2:]
def load(path):
    return json.load(open(path)) if os.path.exists(path) else None
print("| method | runtime | max_batch | joint steps/s | round trips per joint step | world RTPS bytes per joint step | all RTPS bytes per joint step (discovery included) |")
print("|---|---|---:|---:|---:|---:|---:|")
for m in methods:
    for runtime in ("run", "launch"):
        for b in (1, 16):
            d = "%s/%s/%s-%d" % (out, m, runtime, b)
            s = load(d + "/summary.json")
            steps = s["steps_used"]
            trips = world = total = "-"
            sim = load(d + "/proc/sim_server.json") if runtime == "launch" else None
            if sim:
                trips = "%.3f" % (sim["counters"]["lock_steps"] / steps)
            w = load(d + "/wire.json") if runtime == "launch" else None
            if w:
                ch = w["channels"]
                rtps = lambda names: sum(ch[n]["total"]["rtps_bytes"] for n in names if n in ch)
                world = "%.0f" % (rtps(["observation", "action", "rollout_start", "world_other"]) / steps)
                total = "%.0f" % (rtps([n for n in ch if n != "non_rtps"]) / steps)
            name = "in-process" if runtime == "run" else "distributed"
            print("| %s | %s | %d | %.0f | %s | %s | %s |" % (m, name, b, s["steps_per_second"], trips, world, total))
print()
print("episodes.jsonl identical across runtime and max_batch for every method")
PY
