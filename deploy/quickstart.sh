#!/usr/bin/env bash
# Sets everything up (Debian packages, build into build/) and runs the main job on its embedded
# defaults: the distributed runtime (a simulator, four robot agents and a coordinator as
# processes over Cyclone DDS on loopback) on mapping H3, DC-Ada beside the shared policy, at a
# budget that takes about a minute; then prints the comparison and where the results are.
# Extra arguments go to both launches (e.g. --seed 3, --budget 100000, --transport lossy_5).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/deploy/setup.sh"
out="${DCADA_QUICKSTART_OUT:-$here/runs/quickstart}"
budget="${DCADA_QUICKSTART_BUDGET:-150000}"
for method in dcada shared; do
  echo "== distributed run: mapping H3 $method, budget $budget -> $out/$method" >&2
  "$here/deploy/dcada-launch" --env mapping --level H3 --method "$method" --budget "$budget" \
    --out "$out/$method" --overwrite "$@" > /dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys, pathlib
out = pathlib.Path(sys.argv[1])
rows = []
for method in ("dcada", "shared"):
    s = json.loads((out / method / "summary.json").read_text())
    procs = json.loads((out / method / "processes.json").read_text())["processes"]
    rss = max(p["max_rss_mib"] for p in procs)
    rows.append((method, s["episodes"], s["mean_reward"], s["success_rate"], s["mean_progress"],
                 sum(s["accepted_updates"]), s["scalar_feedback_bytes"], s["steps_per_second"], rss))
print("| method | episodes | mean reward | success | progress | accepted updates | scalar feedback bytes | steps/s | max RSS MiB |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    print("| %s | %d | %.1f | %.2f | %.3f | %d | %d | %.0f | %.1f |" % r)
print()
print("results: %s/{dcada,shared}/ (summary.json, episodes.jsonl, metadata.json, processes.json, logs/)" % out)
PY
