#!/usr/bin/env bash
# Sets everything up (Debian packages, build into build/) and runs the main job on its embedded
# defaults: the frozen policy on mapping H3 (configs/experiments/default.pbtxt), with a table.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/deploy/setup.sh"
"$here/build/dcada" rollout --episodes 10 --format table "$@"
