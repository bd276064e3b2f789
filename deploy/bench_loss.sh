#!/usr/bin/env bash
# Loss costs in one command (docs/WIRE.md §Loss): mapping H3 DC-Ada, seed 0, without DDS Security
#   deploy/bench_loss.sh [BUDGET]
# Runs the loss-free reliable run, then lossy_5 and lossy_20 with a reliable world channel and
# with a best-effort world channel that resends late steps (--resend-ms 0.5), and prints each
# one's joint steps/s, its ratio to the loss-free run of the same script, resends, fallbacks,
# and whether its episodes.jsonl is identical to the loss-free run's.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="${DCADA_BUILD_DIR:-$here/build}"
budget="${1:-50000}"
out=$(mktemp -d "${TMPDIR:-/tmp}/dcada-loss-XXXXXX")
trap 'rm -rf "$out"' EXIT
flags=(--env mapping --level H3 --method dcada --seed 0 --budget "$budget" --security off
       --log-level warn)
run() {  # name, extra flags...
  local name=$1
  shift
  "$bin/dcada" launch "${flags[@]}" --out "$out/$name" "$@" > /dev/null
}
run loss_free --transport loopback
for p in lossy_5 lossy_20; do
  run "reliable_$p" --transport "$p" --qos reliable
  run "resend_$p" --transport "$p" --qos best_effort_keep_last_1 --resend-ms 0.5
done
/usr/bin/python3 - "$out" <<'PY'
import filecmp, json, os, sys
out = sys.argv[1]
def load(name, f):
    return json.load(open(os.path.join(out, name, f)))
base = load("loss_free", "summary.json")["steps_per_second"]
print("| run | world channel | joint steps/s | ratio to loss-free | observations resent | fallback actions | identical episodes.jsonl |")
print("|---|---|---:|---:|---:|---:|---|")
for name in ["loss_free", "reliable_lossy_5", "resend_lossy_5", "reliable_lossy_20", "resend_lossy_20"]:
    s = load(name, "summary.json")
    sim = load(name, "proc/sim_server.json")["counters"]
    same = filecmp.cmp(os.path.join(out, "loss_free", "episodes.jsonl"),
                       os.path.join(out, name, "episodes.jsonl"), shallow=False)
    channel = "best effort + resend 0.5 ms" if name.startswith("resend") else "reliable"
    print("| %s | %s | %.0f | %.2f | %d | %d | %s |" % (
        name, channel, s["steps_per_second"], s["steps_per_second"] / base, sim["resent"],
        sim["fallback_actions"], "yes" if same else "NO"))
PY
