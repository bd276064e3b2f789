#!/usr/bin/env bash
# Evaluates the shipped checkpoints beside the seeded random-init policy and the zero action,
# in every environment and level, and prints a Markdown table (the table of docs/PRETRAINING.md).
# usage: deploy/evaluate_policies.sh [--world default|paper] [EPISODES] [SEED] [LEVELS...]
#   EPISODES (default 100) episodes per cell from run seed SEED (default 1000; the training
#   never uses these episode seeds), LEVELS default H0 H1 H2 H3; --world paper evaluates
#   checkpoints/paper/<env>.pb in the paper world preset (docs/SIMULATOR.md §World presets).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dcada="${DCADA_BUILD_DIR:-$here/build}/dcada"
world=default
if [ "${1:-}" = "--world" ]; then world=$2; shift 2; fi
ckdir=checkpoints
[ "$world" = default ] || ckdir=checkpoints/$world
episodes=${1:-100}
seed=${2:-1000}
shift $(( $# > 2 ? 2 : $# )) || true
levels=("$@")
[ ${#levels[@]} -gt 0 ] || levels=(H0 H1 H2 H3)
[ -x "$dcada" ] || { echo "evaluate_policies: build first ($dcada missing)" >&2; exit 1; }

echo "| env | level | policy | reward (mean ± std) | success | progress (mean ± std) | steps |"
echo "|---|---|---|---:|---:|---:|---:|"
for env in warehouse search_rescue mapping; do
  for level in "${levels[@]}"; do
    for policy in checkpoint random-init zero-action; do
      case $policy in
        checkpoint) flags=(--checkpoint "$ckdir/$env.pb") ;;
        random-init) flags=(--random-policy) ;;
        zero-action) flags=(--zero-action) ;;
      esac
      "$dcada" rollout --world "$world" --env "$env" --level "$level" --episodes "$episodes" --seed "$seed" \
        "${flags[@]}" --log-level off | tail -n 1 |
        /usr/bin/env python3 -c '
import json, sys
s = json.loads(sys.stdin.read())
print("| %s | %s | %s | %.1f ± %.1f | %.2f | %.3f ± %.3f | %.0f |" % (
    s["env"], s["level"], sys.argv[1], s["mean_reward"], s["std_reward"], s["success_rate"],
    s["mean_progress"], s["std_progress"], s["mean_steps"]))' "$policy"
    done
  done
done
