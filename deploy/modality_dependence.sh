#!/usr/bin/env bash
# Sensor dependence of the shipped policies: in every environment at H0 (the pretraining team),
# the shipped checkpoint with nothing dropped and with each one modality dropped from every robot
# (`dcada rollout --drop-modality`: its segment gets a missing sensor's neutral fill, as if no
# robot had that sensor), as a Markdown table (the table of docs/PRETRAINING.md §Sensor dependence).
# usage: deploy/modality_dependence.sh [EPISODES] [SEED] [--world W] [--out FILE] [-- ROLLOUT FLAGS...]
#   --world W: the world preset (default or paper) and its checkpoints (checkpoints/<env>.pb or
#   checkpoints/W/<env>.pb); EPISODES (default 100) episodes per row from run seed SEED (default 1000; the training never
#   uses these episode seeds); --out FILE also writes the table to FILE; every flag after `--` is
#   passed to every rollout (e.g. `-- --stress noise`).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dcada="${DCADA_BUILD_DIR:-$here/build}/dcada"
usage="usage: deploy/modality_dependence.sh [EPISODES] [SEED] [--world W] [--out FILE] [-- ROLLOUT FLAGS...]"
world=default
episodes=100
seed=1000
out=""
positional=0
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --) shift; extra=("$@"); break ;;
    --world)
      [ $# -ge 2 ] || { echo "modality_dependence: --world needs a preset; $usage" >&2; exit 2; }
      world=$2; shift 2 ;;
    --out)
      [ $# -ge 2 ] || { echo "modality_dependence: --out needs a file; $usage" >&2; exit 2; }
      out=$2; shift 2 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    -*) echo "modality_dependence: unknown option '$1'; $usage" >&2; exit 2 ;;
    *)
      [[ $1 =~ ^[0-9]+$ ]] || { echo "modality_dependence: '$1' is not a whole number; $usage" >&2; exit 2; }
      case $positional in
        0) episodes=$1 ;;
        1) seed=$1 ;;
        *) echo "modality_dependence: too many arguments; $usage" >&2; exit 2 ;;
      esac
      positional=$((positional + 1)); shift ;;
  esac
done
[ -x "$dcada" ] || { echo "modality_dependence: build first ($dcada missing)" >&2; exit 1; }

table="| env | dropped | mean reward | success % | mean progress |
|---|---|---:|---:|---:|"
for env in warehouse search_rescue mapping; do
  checkpoint="$here/checkpoints/$env.pb"
  [ "$world" = default ] || checkpoint="$here/checkpoints/$world/$env.pb"
  [ -f "$checkpoint" ] || { echo "modality_dependence: $checkpoint missing" >&2; exit 1; }
  for dropped in none lidar rgb depth; do
    flags=()
    [ "$dropped" = none ] || flags=(--drop-modality "$dropped")
    summary=$("$dcada" rollout --world "$world" --env "$env" --level H0 --episodes "$episodes" --seed "$seed" \
      --checkpoint "$checkpoint" "${flags[@]}" "${extra[@]}" --log-level warn | tail -n 1)
    row=$(/usr/bin/env python3 -c '
import json, sys
s = json.loads(sys.argv[1])
dropped = ", ".join(s["dropped_modalities"]) or "none"
print("| %s | %s | %.1f | %.1f | %.3f |" % (
    s["env"], dropped, s["mean_reward"], 100.0 * s["success_rate"], s["mean_progress"]))' "$summary")
    table+=$'\n'"$row"
  done
done
echo "$table"
if [ -n "$out" ]; then printf '%s\n' "$table" >"$out"; fi
