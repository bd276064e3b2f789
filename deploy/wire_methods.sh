#!/usr/bin/env bash
# Bytes on the wire per method at one (env, level, seed), in one command (docs/WIRE.md):
#   deploy/wire_methods.sh OUT_DIR [BUDGET] [extra dcada launch flags...]
# Launches each of the five methods with --capture (root or CAP_NET_RAW) on mapping H3 seed 0,
# keeps OUT_DIR/<method>/ (results, wire.json, wire.md; the pcap is removed once analysed) and
# prints a Markdown table: team-channel bytes vs the 8-bytes-per-return proxy, world bytes per
# step, discovery bytes, and the team channel against what sharing observations would cost.
# A method whose wire.json exists is not run again.
# Without DDS Security unless DCADA_WIRE_SECURITY=sign|encrypt (signed payloads carry the crypto
# header and footer; encrypted ones cannot be attributed to channels: docs/SECURITY.md).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="${DCADA_BUILD_DIR:-$here/build}"
out="${1:?usage: deploy/wire_methods.sh OUT_DIR [BUDGET] [flags...]}"
budget="${2:-200000}"
shift $(( $# >= 2 ? 2 : 1 ))
cd "$here"
for m in dcada shared obs_norm random_perturb local_ft; do
  [ -f "$out/$m/wire.json" ] && continue
  echo "wire_methods: $m (budget $budget)" >&2
  "$bin/dcada" launch --capture --env mapping --level H3 --seed 0 --method "$m" \
    --security "${DCADA_WIRE_SECURITY:-off}" --budget "$budget" --out "$out/$m" --overwrite --log-level warn \
    "$@" > /dev/null
  rm -f "$out/$m/capture.pcap"
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
print("| method | rollouts | team samples | team RTPS bytes | scalar proxy bytes | ratio | "
      "team app bytes | world bytes/step | observation bytes/step/robot | discovery bytes | "
      "observation sharing bytes | sharing / team |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for m in ["dcada", "shared", "obs_norm", "random_perturb", "local_ft"]:
    w = json.load(open(f"{out}/{m}/wire.json"))
    s = json.load(open(f"{out}/{m}/summary.json"))
    ch = w["channels"]
    rtps = lambda c: ch[c]["total"]["rtps_bytes"]
    steps = s["steps_used"]
    world = sum(rtps(c) for c in ("observation", "action", "rollout_start", "world_other"))
    obs = rtps("observation")
    team = rtps("team")
    proxy = s["scalar_feedback_bytes"]
    ratio = "%.0f" % (team / proxy) if proxy else "-"
    app = ch["team"].get("application", {}).get("serialized_bytes", "-")
    # sharing observations: one robot's observation bytes per step (as the world channel
    # carries them) x 4 robots x steps
    per_robot = obs / steps / 4
    sharing = per_robot * 4 * steps
    print(f"| {m} | {s['rollouts']} | {s['team_messages']} | {team} | {proxy} | {ratio} | "
          f"{app} | {world / steps:.0f} | {per_robot:.0f} | {rtps('discovery')} | "
          f"{sharing:.0f} | {sharing / team:.0f} |")
PY
