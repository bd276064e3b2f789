#!/usr/bin/env bash
# Runs the published experiment suite in one world preset and commits-ready copies its results:
# the main sweep, the H3 ablations, the ten-seed check and the H3 stress suite (configs/sweeps/),
# at the full budget, in process, into one sweep directory; then the report and the summaries.
# usage: deploy/run_suite.sh [--world default|paper] [--jobs N] [--sweep DIR] [--results DIR]
#   --world    world preset (default: default)
#   --jobs     runs at a time (default: the number of cores)
#   --sweep    the sweep directory (episode logs included; not for the repository;
#              default: sweeps/<world>); an interrupted suite resumes from it
#   --results  where the summaries, the sweep records and the report go (default:
#              results/<world>): runs/**/summary.json, sweeps/<plan>.json, report/
# Every plan's wall time is in results/<world>/sweeps/<plan>.json (docs/RESULTS.md cites them).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dcada="${DCADA_BUILD_DIR:-$here/build}/dcada"
world=default
jobs=$(nproc)
sweep=
results=
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --sweep) sweep=$2; shift ;;
    --results) results=$2; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "run_suite.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$dcada" ] || { echo "run_suite: build first ($dcada missing)" >&2; exit 1; }
sweep=${sweep:-$here/sweeps/$world}
results=${results:-$here/results/$world}
mkdir -p "$sweep" "$results/sweeps"

for plan in main h3_ablations h3_ten_seed h3_stress; do
  echo "run_suite: $world: $plan"
  "$dcada" sweep --plan "$here/configs/sweeps/$plan.pbtxt" --world "$world" --jobs "$jobs" \
    --out "$sweep"
  cp "$sweep/sweep.json" "$results/sweeps/$plan.json"
done

# the summaries (not the episode logs), then the report over all of them
(cd "$sweep" && find runs -name summary.json) | while read -r f; do
  mkdir -p "$results/$(dirname "$f")"
  cp "$sweep/$f" "$results/$f"
done
"$dcada" report "$sweep" --out "$results/report"
echo "run_suite: $world done: $results"
