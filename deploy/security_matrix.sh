#!/usr/bin/env bash
# The rogue matrix of docs/SECURITY.md: a hostile participant (dcada_rogue, built with the tests)
# in the domain of a run, in each identity mode, trying every attack at once; one Markdown table
# of what each attack achieved, and whether the run ended as the undisturbed one.
#   deploy/security_matrix.sh [BUDGET]        (default 20000; mapping H3 dcada seed 3)
# Modes: none (no DDS Security), other_ca (an identity of the rogue's own CA, which grants it
# every topic it attacks), robot1 (the run's own robot 1 identity), each against a run with --security sign; and none against a run with
# --security off. Uses domains 90..93 of this machine (each run's own), loopback only.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="${DCADA_BUILD_DIR:-$here/build}"
rogue="$bin/tests/security/dcada_rogue"
budget="${1:-20000}"
[ -x "$rogue" ] || { echo "security_matrix: $rogue is missing (build the tests)" >&2; exit 2; }
out=$(mktemp -d "${TMPDIR:-/tmp}/dcada-security-matrix-XXXXXX")
trap 'pkill -f "$out" 2>/dev/null || true; rm -rf "$out"' EXIT
flags=(--env mapping --level H3 --method dcada --seed 3 --budget "$budget" --log-level warn)
"$bin/dcada" run "${flags[@]}" --out "$out/local" > /dev/null
row=0
for mode in none other_ca robot1 off; do
  domain=$((90 + row))
  row=$((row + 1))
  dir="$out/$mode"
  mkdir -p "$dir"
  "$bin/dcada" security init "$dir/pki" --domain "$domain" > /dev/null
  id=()
  [ "$mode" = other_ca ] && id=(--own-ca "$dir/other")
  [ "$mode" = robot1 ] && id=(--security-dir "$dir/pki" --identity robot1)
  "$rogue" --domain "$domain" --out "$dir/rogue.json" --seconds 120 "${id[@]}" &
  pid=$!
  sleep 0.3
  security=(--security sign --security-dir "$dir/pki")
  [ "$mode" = off ] && security=(--security off)
  set +e
  "$bin/dcada" launch "${flags[@]}" --domain "$domain" --share-domain "${security[@]}" --out "$dir/run" \
    > /dev/null 2> "$dir/launch.err"
  echo $? > "$dir/exit"
  set -e
  kill -TERM "$pid"
  wait "$pid" || true
done
python3 - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
local = open(os.path.join(out, "local", "episodes.jsonl")).read()
attacks = ["read", "report", "decision", "action", "abort", "status"]
print("| rogue | run | " + " | ".join(attacks) + " | run outcome |")
print("|---|---|" + "---|" * len(attacks) + "---|")
for mode in ["none", "other_ca", "robot1", "off"]:
    d = os.path.join(out, mode)
    r = json.load(open(os.path.join(d, "rogue.json")))
    cells = []
    for a in attacks:
        x = r["attacks"][a]
        if not x["created"]:
            cells.append("refused (%s)" % x["error"])
        elif a == "read":
            cells.append("%d read, %d matched" % (x["read"], x["max_matched"]))
        else:
            cells.append("%d written, %d matched" % (x["written"], x["max_matched"]))
    code = int(open(os.path.join(d, "exit")).read())
    ep = os.path.join(d, "run", "episodes.jsonl")
    same = os.path.exists(ep) and open(ep).read() == local
    outcome = "exit %d, episodes %s" % (code, "identical" if same else "none" if not os.path.exists(ep) else "DIFFERENT")
    if code != 0:
        err = open(os.path.join(d, "launch.err")).read()
        at = err.find("on topic ")
        outcome += "; " + (err[at:at + 45].split(" that")[0] if at >= 0 else "no topic named")
    run = "off" if mode == "off" else "sign"
    name = {"none": "no certificate", "other_ca": "own CA, all topics", "robot1": "valid robot 1", "off": "no certificate"}[mode]
    print("| %s | %s | %s | %s |" % (name, run, " | ".join(cells), outcome))
EOF
